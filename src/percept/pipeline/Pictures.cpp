#include "percept/pipeline/Pictures.hpp"

#include "percept/io/Preview.hpp"
#include "percept/pose/Draw.hpp"

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace percept::pipeline {
namespace {

ColorImage ToImage(const cv::Mat& rgb) {
    ColorImage out(rgb.cols, rgb.rows, 3);
    for (int y = 0; y < rgb.rows; ++y) std::memcpy(out.Row(y), rgb.ptr(y), static_cast<std::size_t>(rgb.cols) * 3);
    return out;
}

cv::Mat ToMat(const ColorImage& image) {
    return cv::Mat(image.height(), image.width(), CV_8UC3, const_cast<std::uint8_t*>(image.data())).clone();
}

}  // namespace

ColorImage Viewable(const Frame& f) {
    if (!f.color.empty()) return f.color;
    if (!f.ir.empty()) return io::StretchIr(f.ir);
    if (!f.depth.empty()) return io::FalseColorDepth(f.depth, f.camera ? f.camera->depth_unit_m : 0.001, 0.5, 8.0);
    return {};
}

ColorImage SnapshotTile(ColorImage image, const CameraInfo* camera, const Isometry3d& T_world_cam,
                        const std::vector<Track>& tracks, const std::string& label) {
    const bool color = camera && camera->color && image.width() == camera->color->width();
    const Intrinsics* K = !camera ? nullptr : color ? &*camera->color : camera->depth ? &*camera->depth : nullptr;
    std::vector<Skeleton2D> people;
    std::vector<std::pair<Eigen::Vector2d, std::string>> names;  // over each head: the identity
    if (K) {
        const Isometry3d T_img_world = (color ? camera->T_cam_color.inverse() : Isometry3d::Identity()) * T_world_cam.inverse();
        for (const Track& t : tracks) {
            if (!t.skeleton) continue;
            Skeleton2D p;
            p.id = t.id;
            p.score = t.confidence;
            for (int j = 0; j < kNumJoints; ++j) {
                const Joint3D& q = t.skeleton->joints[j];
                if (!q.valid) continue;
                const Eigen::Vector3d pc = T_img_world * q.position;
                if (pc.z() < 0.1) continue;
                p.joints[j].pixel = K->Project(pc);
                p.joints[j].valid = K->Contains(p.joints[j].pixel);
                p.joints[j].score = 1.0f;
            }
            // The identity from face re-identification, above the id DrawSkeletons writes.
            if (const Joint2D& nose = p[Joint::kNose]; nose.valid && (t.stable_id >= 0 || !t.name.empty()))
                names.emplace_back(nose.pixel, t.name.empty() ? fmt::format("P{}", t.stable_id) : t.name);
            people.push_back(p);
        }
    }
    if (!image.empty()) pose::DrawSkeletons(image, people);
    const cv::Mat rgb = image.empty() ? cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 40, 40)) : ToMat(image);
    cv::Mat small;
    cv::resize(rgb, small, cv::Size(400, std::max(1, rgb.rows * 400 / std::max(1, rgb.cols))), 0, 0, cv::INTER_AREA);
    cv::putText(small, label, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
    const double scale = double(small.cols) / std::max(1, rgb.cols);
    for (const auto& [px, text] : names)
        cv::putText(small, text, {int(px.x() * scale) - 8, int(px.y() * scale) - 22}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                    {255, 255, 0}, 1, cv::LINE_AA);
    return ToImage(small);
}

ColorImage Mosaic(const std::vector<std::vector<ColorImage>>& tile_rows) {
    std::vector<cv::Mat> rows;
    for (const auto& tiles : tile_rows) {
        if (tiles.empty()) continue;
        std::vector<cv::Mat> mats;
        int hmax = 0;
        for (const auto& t : tiles) hmax = std::max(hmax, t.height());
        for (const auto& t : tiles) {
            cv::Mat m = ToMat(t);
            if (m.rows < hmax) cv::copyMakeBorder(m, m, 0, hmax - m.rows, 0, 0, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
            mats.push_back(m);
        }
        cv::Mat row;
        cv::hconcat(mats, row);
        rows.push_back(row);
    }
    if (rows.empty()) return {};
    int wmax = 0;
    for (const auto& r : rows) wmax = std::max(wmax, r.cols);
    for (auto& r : rows)
        if (r.cols < wmax) cv::copyMakeBorder(r, r, 0, 0, 0, wmax - r.cols, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    cv::Mat all;
    cv::vconcat(rows, all);
    return ToImage(all);
}

ColorImage TopView(const NetworkInfo& network, const Paths& tracks, const Paths& truth) {
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    auto extend = [&](const Eigen::Vector2d& p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    };
    for (const auto& c : network.cameras)
        if (c.mount == Mount::kFixed) extend(c.T_world_cam.translation().head<2>());
    for (const auto* m : {&tracks, &truth})
        for (const auto& [id, pts] : *m)
            for (const auto& p : pts) extend(p);
    if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
    lo -= Eigen::Vector2d(0.5, 0.5);
    hi += Eigen::Vector2d(0.5, 0.5);
    const double scale = 800.0 / std::max(1.0, std::max(hi.x() - lo.x(), hi.y() - lo.y()));
    const int w = static_cast<int>((hi.x() - lo.x()) * scale), h = static_cast<int>((hi.y() - lo.y()) * scale);
    cv::Mat img(h + 30, w, CV_8UC3, cv::Scalar(255, 255, 255));
    auto px = [&](const Eigen::Vector2d& p) {
        return cv::Point(static_cast<int>((p.x() - lo.x()) * scale), static_cast<int>((hi.y() - p.y()) * scale));
    };
    // A 1 m grid, coarser by powers of ten over large extents (at most ~100 lines a side; a
    // camera placed kilometres away made the 1 m loop run for ever).
    const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    const double grid = std::pow(10.0, std::max(0.0, std::ceil(std::log10(std::max(1.0, extent) / 100.0))));
    for (double x = std::ceil(lo.x() / grid) * grid; x <= hi.x(); x += grid)
        cv::line(img, px({x, lo.y()}), px({x, hi.y()}), {230, 230, 230});
    for (double y = std::ceil(lo.y() / grid) * grid; y <= hi.y(); y += grid)
        cv::line(img, px({lo.x(), y}), px({hi.x(), y}), {230, 230, 230});
    for (const auto& [id, pts] : truth)
        for (std::size_t i = 1; i < pts.size(); ++i) cv::line(img, px(pts[i - 1]), px(pts[i]), {170, 170, 170}, 5, cv::LINE_AA);
    for (const auto& [id, pts] : tracks) {
        const auto rgb = pose::PersonColor(static_cast<std::size_t>(id));  // as in the snapshots
        const cv::Scalar color(rgb[0], rgb[1], rgb[2]);
        for (std::size_t i = 1; i < pts.size(); ++i) cv::line(img, px(pts[i - 1]), px(pts[i]), color, 2, cv::LINE_AA);
        if (!pts.empty())
            cv::putText(img, fmt::format("#{}", id), px(pts.front()) + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                        color, 1, cv::LINE_AA);
    }
    for (const auto& c : network.cameras) {
        if (c.mount != Mount::kFixed) continue;
        const cv::Point p = px(c.T_world_cam.translation().head<2>());
        const Eigen::Vector3d z = c.T_world_cam.linear().col(2);
        const Eigen::Vector2d dir = z.head<2>().norm() > 1e-6 ? Eigen::Vector2d(z.head<2>().normalized()) : Eigen::Vector2d(1, 0);
        cv::arrowedLine(img, p, px(c.T_world_cam.translation().head<2>() + 0.6 * dir), {0, 0, 0}, 2, cv::LINE_AA);
        cv::putText(img, c.id, p + cv::Point(6, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    }
    cv::putText(img, fmt::format("tracks (colour, #id at the start), ground truth (grey), grid {:g} m", grid), {8, h + 20},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
    return ToImage(img);
}

}  // namespace percept::pipeline
