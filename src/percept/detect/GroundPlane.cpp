#include "percept/detect/GroundPlane.hpp"

#include "percept/core/Ransac.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>
#include <vector>

namespace percept::detect {
namespace {

std::optional<Plane> PlaneThrough(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
    const Eigen::Vector3d n = (b - a).cast<double>().cross((c - a).cast<double>());
    const double len = n.norm();
    if (len < 1e-6) return std::nullopt;
    Plane p;
    p.normal = n / len;
    p.d = -p.normal.dot(a.cast<double>());
    if (p.d < 0) {
        p.normal = -p.normal;
        p.d = -p.d;
    }
    return p;
}

}  // namespace

Plane Plane::FromCalibration(const Isometry3d& T_world_cam) {
    Plane p;
    p.normal = T_world_cam.linear().row(2).transpose();
    p.normal.normalize();
    p.d = T_world_cam.translation().z();
    return p;
}

std::string_view ToString(GroundStatus s) {
    switch (s) {
        case GroundStatus::kCalibrated: return "calibrated";
        case GroundStatus::kEstimated: return "estimated";
        case GroundStatus::kTracked: return "tracked";
        case GroundStatus::kNoFloor: return "no floor";
    }
    return "?";
}

std::optional<Plane> FitPlane(std::span<const Eigen::Vector3f> points) {
    if (points.size() < 3) return std::nullopt;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : points) mean += p.cast<double>();
    mean /= static_cast<double>(points.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& p : points) {
        const Eigen::Vector3d q = p.cast<double>() - mean;
        C += q * q.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    if (es.info() != Eigen::Success || es.eigenvalues()(1) < 1e-12) return std::nullopt;
    Plane p;
    p.normal = es.eigenvectors().col(0).normalized();
    p.d = -p.normal.dot(mean);
    if (p.d < 0) {
        p.normal = -p.normal;
        p.d = -p.d;
    }
    return p;
}

GroundPlaneEstimator::GroundPlaneEstimator(GroundPlaneConfig config) : config_(config), rng_(config.seed) {}

bool GroundPlaneEstimator::Acceptable(const Plane& p) const {
    if (!p.normal.allFinite() || !std::isfinite(p.d) || p.d < 0.05) return false;
    const double cos_tilt = -p.normal.y();  // the camera's up axis is -y
    if (cos_tilt < std::cos(config_.max_tilt_deg * std::numbers::pi / 180.0)) return false;
    if (config_.camera_height_prior_m > 0 &&
        std::abs(p.d - config_.camera_height_prior_m) > config_.camera_height_tolerance_m)
        return false;
    return true;
}

GroundStatus GroundPlaneEstimator::Update(std::span<const Eigen::Vector3f> points, std::span<const int> rows,
                                          int image_height) {
    const auto inliers_of = [&](const Plane& pl, std::vector<Eigen::Vector3f>& out) {
        out.clear();
        for (const auto& p : points)
            if (std::abs(pl.Height(p.cast<double>())) < config_.inlier_threshold_m) out.push_back(p);
    };
    std::vector<Eigen::Vector3f> inliers;
    // Tracking: the previous floor, refined on its inliers in this frame.
    if (plane_) {
        inliers_of(*plane_, inliers);
        if (inliers.size() >= config_.min_inliers) {
            if (auto refined = FitPlane(inliers); refined && Acceptable(*refined)) {
                plane_ = refined;
                return GroundStatus::kTracked;
            }
        }
    }
    // RANSAC on the lower part of the image.
    std::vector<std::size_t> lower;
    const int first_row = static_cast<int>(image_height * (1.0 - config_.lower_fraction));
    for (std::size_t i = 0; i < points.size(); ++i)
        if (i >= rows.size() || rows[i] >= first_row) lower.push_back(i);
    if (lower.size() < std::max<std::size_t>(3, config_.min_inliers / 2)) return GroundStatus::kNoFloor;
    // Score hypotheses on at most 2000 of the lower points.
    const std::size_t stride = std::max<std::size_t>(1, lower.size() / 2000);
    const std::optional<Plane> best = RansacThreePoint<Plane>(
        lower.size(), config_.iterations, stride, rng_,
        [&](std::size_t i0, std::size_t i1, std::size_t i2) -> std::optional<Plane> {
            const auto h = PlaneThrough(points[lower[i0]], points[lower[i1]], points[lower[i2]]);
            if (!h || !Acceptable(*h)) return std::nullopt;
            return h;
        },
        [&](const Plane& h, std::size_t k) {
            return std::abs(h.Height(points[lower[k]].cast<double>())) < config_.inlier_threshold_m;
        });
    if (!best) return GroundStatus::kNoFloor;
    inliers_of(*best, inliers);
    if (inliers.size() < config_.min_inliers) return GroundStatus::kNoFloor;
    auto refined = FitPlane(inliers);
    if (!refined || !Acceptable(*refined)) return GroundStatus::kNoFloor;
    plane_ = refined;
    return GroundStatus::kEstimated;
}

}  // namespace percept::detect
