#include "percept/fusion/Draw.hpp"

#include "percept/fusion/BodyParts.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace percept::fusion {

std::array<std::uint8_t, 3> PartColor(int label) {
    // Left parts warm, right parts cool, the centre (neck) white; one hue step per body region.
    static constexpr std::array<std::array<std::uint8_t, 3>, kNumLabels> kColors = {{
        {0, 0, 0},       {255, 80, 80},   {80, 80, 255},  {255, 255, 255}, {255, 160, 60},  {60, 160, 255},
        {200, 120, 40},  {40, 120, 200},  {255, 220, 0},  {0, 220, 255},   {255, 0, 160},   {160, 0, 255},
        {240, 140, 140}, {140, 140, 240}, {255, 0, 0},    {0, 0, 255},     {180, 220, 60},  {60, 220, 180},
        {120, 255, 0},   {0, 255, 120},   {150, 100, 60}, {60, 100, 150},  {255, 255, 120}, {120, 255, 255},
    }};
    return label >= 0 && label < kNumLabels ? kColors[static_cast<std::size_t>(label)] : std::array<std::uint8_t, 3>{128, 128, 128};
}

ColorImage DrawDepthSkeleton(const DepthSkeletonResult& r, int panel_height) {
    if (r.image.empty() || r.labels.empty()) return ColorImage(16, 16, 3, 0);
    const int w = r.image.depth.width(), h = r.image.depth.height();
    const int margin = 10;
    const int x0 = std::max(0, r.image.x0 - margin), y0 = std::max(0, r.image.y0 - margin);
    const int x1 = std::min(w - 1, r.image.x1 + margin), y1 = std::min(h - 1, r.image.y1 + margin);
    const int cw = x1 - x0 + 1, ch = y1 - y0 + 1;
    const double scale = double(panel_height) / ch;
    const int pw = std::max(1, static_cast<int>(std::lround(cw * scale)));
    float near = 1e9f, far = 0;
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
            if (r.labels(x, y) > 0) near = std::min(near, r.image.depth(x, y)), far = std::max(far, r.image.depth(x, y));
    cv::Mat depth(ch, cw, CV_8UC3, cv::Scalar(0, 0, 0)), labels(ch, cw, CV_8UC3, cv::Scalar(0, 0, 0));
    for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x) {
            const float d = r.image.depth(x0 + x, y0 + y);
            const int l = r.labels(x0 + x, y0 + y);
            if (l > 0) {
                const int g = far > near ? static_cast<int>(255 - 200 * (d - near) / (far - near)) : 200;
                depth.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(g), cv::saturate_cast<uchar>(g), cv::saturate_cast<uchar>(g));
            }
            const auto c = PartColor(l);
            labels.at<cv::Vec3b>(y, x) = cv::Vec3b(c[0], c[1], c[2]);
        }
    cv::Mat a, b;
    cv::resize(depth, a, {pw, panel_height}, 0, 0, cv::INTER_NEAREST);
    cv::resize(labels, b, {pw, panel_height}, 0, 0, cv::INTER_NEAREST);
    cv::Mat c = b * 0.5;
    // Joints and bones, projected into the image.
    const Isometry3d T_image_world = r.T_world_image.inverse();
    std::array<std::optional<cv::Point>, kNumJoints> px;
    for (int j = 0; j < kNumJoints; ++j) {
        const Joint3D& jt = r.skeleton.joints[static_cast<std::size_t>(j)];
        if (!jt.valid) continue;
        const Eigen::Vector3d p = T_image_world * jt.position;
        if (p.z() <= 0.05) continue;
        const double u = r.intrinsics.fx() * p.x() / p.z() + r.intrinsics.cx(), v = r.intrinsics.fy() * p.y() / p.z() + r.intrinsics.cy();
        px[static_cast<std::size_t>(j)] = cv::Point(static_cast<int>(std::lround((u - x0) * scale)), static_cast<int>(std::lround((v - y0) * scale)));
    }
    for (const auto& [pj, cj] : Bones())
        if (px[static_cast<std::size_t>(Index(pj))] && px[static_cast<std::size_t>(Index(cj))])
            cv::line(c, *px[static_cast<std::size_t>(Index(pj))], *px[static_cast<std::size_t>(Index(cj))], cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    for (int j = 0; j < kNumJoints; ++j)
        if (px[static_cast<std::size_t>(j)]) cv::circle(c, *px[static_cast<std::size_t>(j)], 4, cv::Scalar(255, 255, 0), cv::FILLED, cv::LINE_AA);
    cv::Mat all;
    cv::hconcat(std::vector<cv::Mat>{a, b, c}, all);
    ColorImage out(all.cols, all.rows, 3);
    for (int y = 0; y < all.rows; ++y) std::copy(all.ptr<uchar>(y), all.ptr<uchar>(y) + all.cols * 3, out.Row(y));
    return out;
}

}  // namespace percept::fusion
