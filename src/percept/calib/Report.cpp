#include "percept/calib/Report.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace percept::calib {
namespace {

cv::Mat Wrap(ColorImage& image) { return cv::Mat(image.height(), image.width(), CV_8UC3, image.data()); }

cv::Scalar Hue(std::size_t i) {
    // Well-separated colours (golden-ratio hue steps), as RGB.
    const double h = std::fmod(static_cast<double>(i) * 0.618034, 1.0) * 6.0;
    const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h)) {
        case 0: r = 1, g = x; break;
        case 1: r = x, g = 1; break;
        case 2: g = 1, b = x; break;
        case 3: g = x, b = 1; break;
        case 4: r = x, b = 1; break;
        default: r = 1, b = x; break;
    }
    return {40 + 200 * r, 40 + 200 * g, 40 + 200 * b};
}

}  // namespace

ColorImage DrawCoverage(const BoardSpec& board, const Intrinsics& k, const std::vector<BoardDetection>& views,
                        const std::vector<Isometry3d>& T_cam_board) {
    ColorImage out(k.width(), k.height(), 3, 30);
    cv::Mat m = Wrap(out);
    for (int x = 0; x < k.width(); x += std::max(1, k.width() / 8)) cv::line(m, {x, 0}, {x, k.height() - 1}, {70, 70, 70});
    for (int y = 0; y < k.height(); y += std::max(1, k.height() / 6)) cv::line(m, {0, y}, {k.width() - 1, y}, {70, 70, 70});
    const int radius = std::max(1, k.width() / 400);
    for (std::size_t v = 0; v < views.size(); ++v) {
        const auto& d = views[v];
        for (std::size_t i = 0; i < d.size(); ++i) {
            const cv::Point p(static_cast<int>(std::lround(d.pixels[i].x())), static_cast<int>(std::lround(d.pixels[i].y())));
            cv::circle(m, p, radius, Hue(v), cv::FILLED);
            if (v < T_cam_board.size()) {
                const Eigen::Vector3d c = T_cam_board[v] * board.Corner(d.ids[i]);
                if (c.z() <= 0) continue;
                const Eigen::Vector2d e = (d.pixels[i] - k.Project(c)) * 20.0;
                cv::line(m, p, p + cv::Point(static_cast<int>(e.x()), static_cast<int>(e.y())), {255, 40, 40});
            }
        }
    }
    cv::putText(m, "corners of the used views; red: residual x20", {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {230, 230, 230});
    return out;
}

ColorImage DrawTopView(const NetworkInfo& network, double range_m) {
    // Each fixed camera's field of view on the floor plane: rays through the image's left to
    // right edge at mid-height, out to range_m (at most the cameras' extent).
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const auto& c : network.cameras) {
        if (c.mount != Mount::kFixed) continue;
        lo = lo.cwiseMin(c.T_world_cam.translation().head<2>());
        hi = hi.cwiseMax(c.T_world_cam.translation().head<2>());
    }
    if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
    const double range = std::clamp((hi - lo).norm(), 1.0, range_m);
    std::vector<std::pair<std::size_t, std::vector<Eigen::Vector2d>>> fans;
    for (std::size_t i = 0; i < network.cameras.size(); ++i) {
        const auto& c = network.cameras[i];
        if (c.mount != Mount::kFixed || !(c.color || c.depth)) continue;
        const Intrinsics& k = c.has_color && c.color ? *c.color : *c.depth;
        const Isometry3d T = c.has_color && c.color ? c.T_world_cam * c.T_cam_color : c.T_world_cam;
        std::vector<Eigen::Vector2d> fan{T.translation().head<2>()};
        for (int s = 0; s <= 8; ++s) {
            const Eigen::Vector2d n = k.Normalize({(k.width() - 1) * s / 8.0, (k.height() - 1) / 2.0});
            const Eigen::Vector3d d = T.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0);
            if (d.head<2>().norm() < 1e-6) continue;
            fan.push_back(fan.front() + d.head<2>().normalized() * range);
        }
        for (const auto& p : fan) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        fans.emplace_back(i, std::move(fan));
    }
    lo -= Eigen::Vector2d(0.5, 0.5);
    hi += Eigen::Vector2d(1.2, 0.7);  // room for the labels on the right and the title on top
    const double scale = 600.0 / std::max(hi.x() - lo.x(), hi.y() - lo.y());
    const int w = static_cast<int>((hi.x() - lo.x()) * scale) + 1, h = static_cast<int>((hi.y() - lo.y()) * scale) + 1;
    ColorImage out(w, h, 3, 255);
    cv::Mat m = Wrap(out);
    auto px = [&](const Eigen::Vector2d& p) {
        return cv::Point(static_cast<int>((p.x() - lo.x()) * scale), static_cast<int>((hi.y() - p.y()) * scale));
    };
    for (double x = std::ceil(lo.x()); x <= hi.x(); x += 1) cv::line(m, px({x, lo.y()}), px({x, hi.y()}), {225, 225, 225});
    for (double y = std::ceil(lo.y()); y <= hi.y(); y += 1) cv::line(m, px({lo.x(), y}), px({hi.x(), y}), {225, 225, 225});
    cv::line(m, px({0, 0}), px({1, 0}), {220, 40, 40}, 2);
    cv::line(m, px({0, 0}), px({0, 1}), {40, 160, 40}, 2);
    for (const auto& [i, fan] : fans) {
        std::vector<cv::Point> poly;
        for (const auto& p : fan) poly.push_back(px(p));
        const cv::Scalar colour = Hue(i);
        cv::Mat overlay = m.clone();
        cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly}, colour);
        cv::addWeighted(overlay, 0.18, m, 0.82, 0, m);
        cv::circle(m, poly.front(), 5, colour, cv::FILLED);
        cv::putText(m, network.cameras[i].id, poly.front() + cv::Point(7, -7), cv::FONT_HERSHEY_SIMPLEX, 0.5, {20, 20, 20});
    }
    cv::putText(m, "top view, 1 m grid; x red, y green", {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {60, 60, 60});
    return out;
}

double BoardDepthRatio(const BoardSpec& board, const Intrinsics& depth_k, const Isometry3d& T_depth_board,
                       const DepthImage& depth, double unit_m) {
    std::vector<double> ratios;
    for (int id = 0; id < board.CornerCount(); ++id) {
        const Eigen::Vector3d p = T_depth_board * board.Corner(id);
        if (p.z() <= 0.05) continue;
        const Eigen::Vector2d q = depth_k.Project(p);
        const int x = static_cast<int>(std::lround(q.x())), y = static_cast<int>(std::lround(q.y()));
        if (!depth.Contains(x, y) || depth(x, y) == 0) continue;
        ratios.push_back(depth(x, y) * unit_m / p.z());
    }
    if (ratios.size() < 5) return std::nan("");
    std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
    return ratios[ratios.size() / 2];
}

}  // namespace percept::calib
