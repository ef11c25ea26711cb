#include "percept/fusion/Icp.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace percept::fusion {

std::string_view ToString(IcpStatus s) {
    switch (s) {
        case IcpStatus::kAccepted: return "accepted";
        case IcpStatus::kTooFewPoints: return "too few points";
        case IcpStatus::kTooLittleOverlap: return "too little overlap";
        case IcpStatus::kMovedTooFar: return "moved more than the calibration error could";
        case IcpStatus::kDiverged: return "diverged";
        case IcpStatus::kNoImprovement: return "no improvement";
    }
    return "?";
}

std::vector<Eigen::Vector3f> VoxelDownsample(std::span<const Eigen::Vector3f> points, double voxel_m) {
    struct Acc {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
    };
    std::unordered_map<std::uint64_t, Acc> cells;
    cells.reserve(points.size() / 4 + 1);
    const double inv = 1.0 / voxel_m;
    std::vector<std::uint64_t> order;
    for (const auto& p : points) {
        if (!p.allFinite()) continue;
        const auto q = [&](float v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv)) + (1 << 20)) & 0x1fffff; };
        const std::uint64_t key = (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
        auto [it, fresh] = cells.try_emplace(key);
        if (fresh) order.push_back(key);
        it->second.sum += p.cast<double>();
        ++it->second.n;
    }
    std::vector<Eigen::Vector3f> out;
    out.reserve(order.size());
    for (auto k : order) {
        const Acc& a = cells[k];
        out.push_back((a.sum / a.n).cast<float>());
    }
    return out;
}

IcpResult AlignIcp(std::span<const Eigen::Vector3f> source_in, std::span<const Eigen::Vector3f> target_in, const IcpConfig& c) {
    IcpResult r;
    const auto src = VoxelDownsample(source_in, c.voxel_m);
    const auto tgt = VoxelDownsample(target_in, c.voxel_m);
    if (static_cast<int>(src.size()) < c.min_correspondences || static_cast<int>(tgt.size()) < c.min_correspondences) {
        r.status = IcpStatus::kTooFewPoints;
        return r;
    }
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->resize(tgt.size());
    for (std::size_t i = 0; i < tgt.size(); ++i) (*cloud)[i] = pcl::PointXYZ(tgt[i].x(), tgt[i].y(), tgt[i].z());
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(cloud);
    std::vector<int> idx;
    std::vector<float> d2;
    // Target normals by PCA of the nearest neighbours.
    std::vector<Eigen::Vector3d> normals;
    if (c.point_to_plane) {
        normals.resize(tgt.size(), Eigen::Vector3d::Zero());
        const int k = std::max(3, c.normal_neighbours);
        for (std::size_t i = 0; i < tgt.size(); ++i) {
            if (tree.nearestKSearch((*cloud)[i], k, idx, d2) < 3) continue;
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (int j : idx) mean += tgt[static_cast<std::size_t>(j)].cast<double>();
            mean /= static_cast<double>(idx.size());
            Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
            for (int j : idx) {
                const Eigen::Vector3d q = tgt[static_cast<std::size_t>(j)].cast<double>() - mean;
                cov += q * q.transpose();
            }
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
            normals[i] = eig.eigenvectors().col(0);
        }
    }
    Isometry3d T = Isometry3d::Identity();
    const double max_d2 = c.max_correspondence_m * c.max_correspondence_m;
    int pairs = 0;
    double sse = 0;
    for (int it = 0; it < c.max_iterations; ++it) {
        r.iterations = it + 1;
        Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
        Eigen::Vector3d mp = Eigen::Vector3d::Zero(), mq = Eigen::Vector3d::Zero();
        std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pp;
        pairs = 0;
        sse = 0;
        for (const auto& s : src) {
            const Eigen::Vector3d p = T * s.cast<double>();
            if (tree.nearestKSearch(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())), 1, idx, d2) < 1) continue;
            if (d2[0] > max_d2) continue;
            const std::size_t j = static_cast<std::size_t>(idx[0]);
            const Eigen::Vector3d q = tgt[j].cast<double>();
            ++pairs;
            if (c.point_to_plane) {
                const Eigen::Vector3d& n = normals[j];
                if (n.squaredNorm() < 0.5) continue;
                Eigen::Matrix<double, 6, 1> J;
                J.head<3>() = p.cross(n);
                J.tail<3>() = n;
                const double e = (p - q).dot(n);
                A += J * J.transpose();
                b -= J * e;
                sse += e * e;
            } else {
                pp.emplace_back(p, q);
                mp += p, mq += q;
                sse += (p - q).squaredNorm();
            }
        }
        if (it == 0) r.initial_rmse_m = pairs > 0 ? std::sqrt(sse / pairs) : 0;
        if (pairs < c.min_correspondences) {
            r.status = IcpStatus::kTooLittleOverlap;
            r.correspondences = pairs;
            return r;
        }
        Isometry3d step = Isometry3d::Identity();
        if (c.point_to_plane) {
            A += 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();  // a flat overlap leaves a direction free
            const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
            if (!x.allFinite()) {
                r.status = IcpStatus::kDiverged;
                return r;
            }
            const Eigen::Vector3d w = x.head<3>();
            if (w.norm() > 1e-12) step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
            step.translation() = x.tail<3>();
        } else {
            mp /= static_cast<double>(pp.size()), mq /= static_cast<double>(pp.size());
            Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
            for (const auto& [p, q] : pp) H += (p - mp) * (q - mq).transpose();
            Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
            Eigen::Matrix3d R = svd.matrixV() * svd.matrixU().transpose();
            if (R.determinant() < 0) {
                Eigen::Matrix3d V = svd.matrixV();
                V.col(2) *= -1;
                R = V * svd.matrixU().transpose();
            }
            step.linear() = R;
            step.translation() = mq - R * mp;
        }
        T = step * T;
        if (!T.matrix().allFinite()) {
            r.status = IcpStatus::kDiverged;
            return r;
        }
        if (step.translation().norm() < c.converged_m && Eigen::AngleAxisd(step.linear()).angle() < 1e-4) break;
    }
    // The last update's pairs measure the pose before it: measure the final pose's pairs.
    pairs = 0;
    sse = 0;
    for (const auto& s : src) {
        const Eigen::Vector3d p = T * s.cast<double>();
        if (tree.nearestKSearch(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())), 1, idx, d2) < 1 || d2[0] > max_d2) continue;
        const Eigen::Vector3d q = tgt[static_cast<std::size_t>(idx[0])].cast<double>();
        const double e = c.point_to_plane && normals[static_cast<std::size_t>(idx[0])].squaredNorm() > 0.5
                             ? (p - q).dot(normals[static_cast<std::size_t>(idx[0])])
                             : (p - q).norm();
        sse += e * e;
        ++pairs;
    }
    r.correspondences = pairs;
    r.rmse_m = pairs > 0 ? std::sqrt(sse / pairs) : 0;
    if (pairs < c.min_correspondences || !(r.rmse_m <= (1.0 - c.min_improvement) * r.initial_rmse_m)) {
        r.status = pairs < c.min_correspondences ? IcpStatus::kTooLittleOverlap : IcpStatus::kNoImprovement;
        return r;
    }
    const double angle_deg = Eigen::AngleAxisd(T.linear()).angle() * 180.0 / M_PI;
    // The motion of the source's centroid and the rotation are what the guard bounds.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& s : src) centroid += s.cast<double>();
    centroid /= static_cast<double>(src.size());
    const double moved = (T * centroid - centroid).norm();
    if (moved > c.max_translation_m || angle_deg > c.max_rotation_deg) {
        r.status = IcpStatus::kMovedTooFar;
        return r;
    }
    r.T_target_source = T;
    r.status = IcpStatus::kAccepted;
    return r;
}

}  // namespace percept::fusion
