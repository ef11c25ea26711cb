#include "percept/cloud/Registration.hpp"

#include "percept/core/Error.hpp"

#include <cmath>
#include <limits>

namespace percept::cloud {

ColorRegistration::ColorRegistration(const Intrinsics& depth_k, const Intrinsics& color_k,
                                     const Isometry3d& T_color_depth, const RegistrationConfig& config)
    : depth_k_(depth_k), color_k_(color_k), config_(config) {
    PERCEPT_ENSURE(!depth_k.empty() && !color_k.empty(), "registration needs depth and color intrinsics");
    PERCEPT_ENSURE(config.occlusion_tolerance_m > 0, "occlusion_tolerance_m must be > 0");
    R_ = T_color_depth.linear().cast<float>();
    t_ = T_color_depth.translation().cast<float>();
    // A depth pixel covers about (color fx / depth fx) color pixels: one z-buffer cell each, so
    // that the sparse points of a surface still hide what is behind it.
    cell_ = std::max(1, static_cast<int>(std::ceil(color_k.fx() / depth_k.fx())));
}

RegistrationStats ColorRegistration::Register(const PointCloud& cloud, const ColorImage& color,
                                              ColorImage& registered) {
    PERCEPT_ENSURE(cloud.width() == depth_k_.width() && cloud.height() == depth_k_.height(),
                   "the cloud is {}x{}, the depth intrinsics are for {}x{}", cloud.width(), cloud.height(),
                   depth_k_.width(), depth_k_.height());
    PERCEPT_ENSURE(color.width() == color_k_.width() && color.height() == color_k_.height() && color.channels() == 3,
                   "the color image is {}x{}x{}, the color intrinsics are for {}x{} RGB", color.width(),
                   color.height(), color.channels(), color_k_.width(), color_k_.height());
    const std::size_t n = cloud.size();
    const int cw = (color_k_.width() + cell_ - 1) / cell_, ch = (color_k_.height() + cell_ - 1) / cell_;
    zbuf_.assign(static_cast<std::size_t>(cw) * ch, std::numeric_limits<float>::infinity());
    target_.assign(n, -1);
    zc_.assign(n, 0.0f);
    RegistrationStats stats;
    for (std::size_t i = 0; i < n; ++i) {
        if (!cloud.IsValid(i)) continue;
        const Eigen::Vector3f p = R_ * cloud.Point(i) + t_;
        if (p.z() <= 0.0f) {
            ++stats.outside;
            continue;
        }
        const Eigen::Vector2d px = color_k_.Project(p.cast<double>());
        if (!color_k_.Contains(px)) {
            ++stats.outside;
            continue;
        }
        const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
        target_[i] = v * color_k_.width() + u;
        zc_[i] = p.z();
        // Splat over the 3x3 cells around: rounding can leave a cell between two neighbouring
        // points of a surface empty, and a point behind would show through there; the margin
        // also keeps the mixed pixels of an occluder's outline off the points behind it.
        const int cu = u / cell_, cv = v / cell_;
        for (int yy = std::max(0, cv - 1); yy <= std::min(ch - 1, cv + 1); ++yy) {
            for (int xx = std::max(0, cu - 1); xx <= std::min(cw - 1, cu + 1); ++xx) {
                float& z = zbuf_[static_cast<std::size_t>(yy) * cw + xx];
                z = std::min(z, p.z());
            }
        }
    }
    registered.Resize(cloud.width(), cloud.height(), 3);
    registered.Fill(0);
    const float tol = static_cast<float>(config_.occlusion_tolerance_m);
    for (std::size_t i = 0; i < n; ++i) {
        const int t = target_[i];
        if (t < 0) continue;
        const int u = t % color_k_.width(), v = t / color_k_.width();
        if (zc_[i] > zbuf_[static_cast<std::size_t>(v / cell_) * cw + u / cell_] + tol) {
            ++stats.occluded;
            continue;
        }
        const std::uint8_t* c = color.data() + 3 * static_cast<std::size_t>(t);
        std::copy(c, c + 3, registered.data() + 3 * i);
        ++stats.colored;
    }
    return stats;
}

}  // namespace percept::cloud
