#include "percept/fall/Features.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace percept::fall {

bool Obb::ContainsXy(const Eigen::Vector2d& p, double margin) const {
    const Eigen::Vector2d d = p - center.head<2>();
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double u = c * d.x() + s * d.y(), v = -s * d.x() + c * d.y();
    return std::abs(u) <= size.x() / 2 + margin && std::abs(v) <= size.y() / 2 + margin;
}

Obb FloorAlignedObb(std::span<const Eigen::Vector3f> points) {
    Obb box;
    if (points.empty()) return box;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : points) mean += p.head<2>().cast<double>();
    mean /= static_cast<double>(points.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : points) {
        const Eigen::Vector2d d = p.head<2>().cast<double>() - mean;
        cov += d * d.transpose();
    }
    // Principal direction of the footprint (closed form for a symmetric 2x2 matrix).
    box.yaw = 0.5 * std::atan2(2 * cov(0, 1), cov(0, 0) - cov(1, 1));
    const double c = std::cos(box.yaw), s = std::sin(box.yaw);
    double umin = std::numeric_limits<double>::max(), umax = -umin, vmin = umin, vmax = -umin, zmin = umin,
           zmax = -umin;
    for (const auto& p : points) {
        const double x = p.x(), y = p.y();
        const double u = c * x + s * y, v = -s * x + c * y;
        umin = std::min(umin, u), umax = std::max(umax, u);
        vmin = std::min(vmin, v), vmax = std::max(vmax, v);
        zmin = std::min(zmin, double(p.z())), zmax = std::max(zmax, double(p.z()));
    }
    const double uc = (umin + umax) / 2, vc = (vmin + vmax) / 2;
    box.center = Eigen::Vector3d(c * uc - s * vc, s * uc + c * vc, (zmin + zmax) / 2);
    box.size = Eigen::Vector3d(umax - umin, vmax - vmin, zmax - zmin);
    if (box.size.y() > box.size.x()) {  // width is the long side
        std::swap(box.size.x(), box.size.y());
        box.yaw += M_PI / 2;
    }
    return box;
}

PatchFeatures ComputePatchFeatures(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals) {
    PatchFeatures f;
    f.fill(std::numeric_limits<float>::quiet_NaN());
    if (points.empty()) return f;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    float top = -std::numeric_limits<float>::max(), bottom = std::numeric_limits<float>::max();
    for (const auto& p : points) {
        mean += p.cast<double>();
        top = std::max(top, p.z());
        bottom = std::min(bottom, p.z());
    }
    mean /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) {
        const Eigen::Vector3d d = p.cast<double>() - mean;
        cov += d * d.transpose();
    }
    cov /= static_cast<double>(points.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d l = eig.eigenvalues();
    f[0] = static_cast<float>(l[0]);
    f[1] = static_cast<float>(l[1] - l[0]);
    f[2] = static_cast<float>(l[2] - l[1]);
    if (!normals.empty()) {
        double sum = 0, sq = 0;
        for (const auto& n : normals) {
            const double a = std::acos(std::clamp(std::abs(double(n.z())), 0.0, 1.0));
            sum += a;
            sq += a * a;
        }
        const double m = sum / normals.size();
        f[3] = static_cast<float>(m);
        f[4] = static_cast<float>(std::sqrt(std::max(0.0, sq / normals.size() - m * m)));
    } else {
        // No voxel normals: the patch's own plane normal (smallest eigenvector).
        f[3] = static_cast<float>(std::acos(std::clamp(std::abs(eig.eigenvectors()(2, 0)), 0.0, 1.0)));
        f[4] = 0;
    }
    f[5] = top;
    f[6] = bottom;
    const Obb box = FloorAlignedObb(points);
    const double w = box.size.x(), d = box.size.y(), h = box.size.z();
    constexpr double kEps = 1e-3;  // a one-voxel-thin patch still gets finite elongations
    f[7] = static_cast<float>(w);
    f[8] = static_cast<float>(h);
    f[9] = static_cast<float>(d);
    f[10] = static_cast<float>(w * h);
    f[11] = static_cast<float>(d * h);
    f[12] = static_cast<float>(w * d);
    f[13] = static_cast<float>(h / std::max(w, kEps));
    f[14] = static_cast<float>(d / std::max(w, kEps));
    f[15] = static_cast<float>(h / std::max(d, kEps));
    return f;
}

ClusterFeatures ComputeClusterFeatures(const Obb& obb, int positive_patches, double positive_fraction,
                                       std::span<const float> positive_scores) {
    ClusterFeatures f{};
    f[0] = static_cast<float>(obb.size.x());
    f[1] = static_cast<float>(obb.size.z());
    f[2] = static_cast<float>(obb.size.y());
    f[3] = static_cast<float>(positive_patches);
    f[4] = static_cast<float>(positive_fraction);
    for (float s : positive_scores) {
        const int bin = s < 0.25f ? 0 : s < 0.5f ? 1 : s < 1.f ? 2 : 3;
        f[5 + bin] += 1;
    }
    return f;
}

}  // namespace percept::fall
