#include "percept/pose/Lifting.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace percept::pose {
namespace {

constexpr int kMaxRadius = 32;

template <typename T, typename ToMetres>
std::optional<DepthSample> Median(ImageView<const T> depth, const Eigen::Vector2d& pixel,
                                  const LiftConfig& c, ToMetres to_m) {
    if (!std::isfinite(pixel.x()) || !std::isfinite(pixel.y())) return std::nullopt;
    const double r = std::clamp(c.radius_px, 0.0, double(kMaxRadius));
    if (r < 0.5) {  // the nearest pixel alone
        const int x = static_cast<int>(std::lround(pixel.x())), y = static_cast<int>(std::lround(pixel.y()));
        if (!depth.Contains(x, y)) return std::nullopt;
        const double z = to_m(depth(x, y));
        if (!(std::isfinite(z) && z >= c.min_depth_m && z <= c.max_depth_m)) return std::nullopt;
        return DepthSample{z, 0.0, 1};
    }
    const int x0 = std::max(0, static_cast<int>(std::ceil(pixel.x() - r)));
    const int x1 = std::min(depth.width() - 1, static_cast<int>(std::floor(pixel.x() + r)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(pixel.y() - r)));
    const int y1 = std::min(depth.height() - 1, static_cast<int>(std::floor(pixel.y() + r)));
    std::array<float, (2 * kMaxRadius + 1) * (2 * kMaxRadius + 1)> values;
    int n = 0;
    const double r2 = r * r;
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const double dx = x - pixel.x(), dy = y - pixel.y();
            if (dx * dx + dy * dy > r2) continue;
            const double z = to_m(depth(x, y));
            if (std::isfinite(z) && z >= c.min_depth_m && z <= c.max_depth_m) values[n++] = static_cast<float>(z);
        }
    if (n < std::max(1, c.min_valid)) return std::nullopt;
    std::sort(values.begin(), values.begin() + n);
    int end = n;  // the median is taken over values[0, end)
    if (c.prefer_near) {
        for (int i = 1; i < n; ++i)
            if (values[i] - values[i - 1] > c.edge_gap_m) {
                if (i >= std::max(1, static_cast<int>(std::ceil(c.near_fraction * n)))) end = i;
                break;
            }
    }
    const double median = end % 2 ? values[end / 2] : 0.5 * (values[end / 2 - 1] + values[end / 2]);
    n = end;
    DepthSample s;
    s.depth_m = median;
    s.count = n;
    for (int i = 0; i < n; ++i) values[i] = std::abs(values[i] - static_cast<float>(median));
    s.spread_m = 1.4826 * UpperMedianInPlace(values.begin(), values.begin() + n);
    return s;
}

template <typename T>
Skeleton3D Lift(const Skeleton2D& sk, ImageView<const T> depth, const Intrinsics& K, const LiftConfig& c) {
    PERCEPT_ENSURE(K.width() == depth.width() && K.height() == depth.height(),
                   "lifting: intrinsics are for {}x{} but the depth image is {}x{}", K.width(),
                   K.height(), depth.width(), depth.height());
    Skeleton3D out;
    out.score = sk.score;
    out.id = sk.id;
    for (int j = 0; j < kNumJoints; ++j) {
        const Joint2D& in = sk.joints[j];
        Joint3D& o = out.joints[j];
        if (!in.valid) continue;
        const auto d = MedianDepth(depth, in.pixel, c);
        if (!d) continue;  // no depth: missing, not guessed
        const double z = d->depth_m;
        const Eigen::Vector2d n = K.Normalize(in.pixel);
        o.position = {n.x() * z, n.y() * z, z};
        o.position += c.surface_offset_m[static_cast<std::size_t>(j)] * o.position.normalized();
        // Σ = J diag(σu², σv², σz²) Jᵀ with J = ∂(X, Y, Z)/∂(u, v, z).
        const double score = std::clamp(double(in.score), 0.05, 1.0);
        const double su = c.pixel_sigma_px / score;
        double sz = c.depth_sigma_a + c.depth_sigma_b * z + c.depth_sigma_c * z * z;
        sz = std::max(sz, 1e-4);
        double vz = sz * sz;
        if (c.use_spread) vz += d->spread_m * d->spread_m;
        vz += c.axial_model_sigma_m * c.axial_model_sigma_m;
        Eigen::Matrix3d J;
        J << z / K.fx(), 0, n.x(),  //
            0, z / K.fy(), n.y(),   //
            0, 0, 1;
        const Eigen::Vector3d var(su * su, su * su, vz);
        o.covariance = J * var.asDiagonal() * J.transpose();
        o.confidence = in.score;
        o.valid = true;
    }
    if (c.max_depth_from_median_m > 0) {
        std::array<double, kNumJoints> zs{};
        int n = 0;
        for (const auto& jt : out.joints)
            if (jt.valid) zs[static_cast<std::size_t>(n++)] = jt.position.z();
        if (n >= 3) {
            const double median = UpperMedianInPlace(zs.begin(), zs.begin() + n);
            for (auto& jt : out.joints)
                if (jt.valid && std::abs(jt.position.z() - median) > c.max_depth_from_median_m) jt.valid = false;
        }
    }
    // The chest comes from the 2D chest when the shoulders were lifted; recompute it in 3D so it
    // is the midpoint of the lifted shoulders (their depths are better than the chest pixel's).
    out.DeriveChest();
    return out;
}

}  // namespace

std::optional<DepthSample> MedianDepth(ImageView<const float> depth_m, const Eigen::Vector2d& pixel,
                                       const LiftConfig& config) {
    return Median(depth_m, pixel, config, [](float v) { return double(v); });
}

std::optional<DepthSample> MedianDepth(ImageView<const std::uint16_t> depth_mm,
                                       const Eigen::Vector2d& pixel, const LiftConfig& config) {
    return Median(depth_mm, pixel, config,
                  [](std::uint16_t v) { return v == 0 ? std::nan("") : v * 1e-3; });
}

Skeleton3D LiftSkeleton(const Skeleton2D& skeleton, ImageView<const float> depth_m,
                        const Intrinsics& intrinsics, const LiftConfig& config) {
    return Lift(skeleton, depth_m, intrinsics, config);
}

Skeleton3D LiftSkeleton(const Skeleton2D& skeleton, ImageView<const std::uint16_t> depth_mm,
                        const Intrinsics& intrinsics, const LiftConfig& config) {
    return Lift(skeleton, depth_mm, intrinsics, config);
}

std::vector<Skeleton3D> LiftSkeletons(const std::vector<Skeleton2D>& skeletons,
                                      ImageView<const std::uint16_t> depth_mm,
                                      const Intrinsics& intrinsics, const LiftConfig& config,
                                      int min_joints) {
    std::vector<Skeleton3D> out;
    for (const auto& s : skeletons) {
        auto l = LiftSkeleton(s, depth_mm, intrinsics, config);
        if (l.CountValid() >= min_joints) out.push_back(std::move(l));
    }
    return out;
}

Skeleton2D ScalePixels(const Skeleton2D& skeleton, double sx, double sy) {
    Skeleton2D out = skeleton;
    for (auto& j : out.joints) j.pixel = {(j.pixel.x() + 0.5) * sx - 0.5, (j.pixel.y() + 0.5) * sy - 0.5};
    return out;
}

}  // namespace percept::pose
