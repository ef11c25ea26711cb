#include "percept/fusion/Icp.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <unordered_map>

namespace percept::fusion {
namespace {

// A hash grid over the target points for fixed-radius neighbour queries. (PCL's KdTreeFLANN was
// the first choice: its FLANN search opens an OpenMP region per query, which cost ~170 ms per
// registration of 7,000 points on 2 cores, 20x the search itself.)
class Grid {
public:
    Grid(const std::vector<Eigen::Vector3f>& pts, double cell) : pts_(pts), inv_(1.0 / cell) {
        cells_.reserve(pts.size());
        for (std::size_t i = 0; i < pts.size(); ++i) cells_[Key(Cell(pts[i]))].push_back(static_cast<int>(i));
    }
    // The nearest point within `radius` (at most half the cell size) of p, or -1; d2 its squared
    // distance. The ball lies in the 2x2x2 cells nearest p's corner of its cell.
    int Nearest(const Eigen::Vector3f& p, float radius, float& d2) const {
        int best = -1;
        d2 = radius * radius;
        ForBlock(p, [&](int i) {
            const float d = (pts_[static_cast<std::size_t>(i)] - p).squaredNorm();
            if (d <= d2) d2 = d, best = i;
        });
        return best;
    }
    // Every point within `radius` (at most half the cell size) of p.
    void Within(const Eigen::Vector3f& p, float radius, std::vector<int>& out) const {
        out.clear();
        ForBlock(p, [&](int i) {
            if ((pts_[static_cast<std::size_t>(i)] - p).squaredNorm() <= radius * radius) out.push_back(i);
        });
    }

private:
    template <typename F>
    void ForBlock(const Eigen::Vector3f& p, F&& f) const {
        const Eigen::Vector3f q = p * static_cast<float>(inv_);
        const Eigen::Vector3i c(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())), static_cast<int>(std::floor(q.z())));
        // The lower corner of the 2x2x2 block: this cell, or the one below where p sits in its lower half.
        const Eigen::Vector3i lo(c.x() - (q.x() - c.x() < 0.5f), c.y() - (q.y() - c.y() < 0.5f), c.z() - (q.z() - c.z() < 0.5f));
        for (int dx = 0; dx <= 1; ++dx)
            for (int dy = 0; dy <= 1; ++dy)
                for (int dz = 0; dz <= 1; ++dz) {
                    const auto it = cells_.find(Key(lo + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells_.end()) continue;
                    for (int i : it->second) f(i);
                }
    }
    Eigen::Vector3i Cell(const Eigen::Vector3f& p) const {
        return {static_cast<int>(std::floor(p.x() * inv_)), static_cast<int>(std::floor(p.y() * inv_)),
                static_cast<int>(std::floor(p.z() * inv_))};
    }
    static std::uint64_t Key(const Eigen::Vector3i& c) {
        return (std::uint64_t(c.x() + (1 << 20)) << 42) | (std::uint64_t(c.y() + (1 << 20)) << 21) | std::uint64_t(c.z() + (1 << 20));
    }
    const std::vector<Eigen::Vector3f>& pts_;
    double inv_;
    std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

}  // namespace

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

struct IcpTarget::Impl {
    std::vector<Eigen::Vector3f> tgt;
    std::vector<Eigen::Vector3d> normals;
    std::unique_ptr<Grid> grid;
};

IcpTarget::IcpTarget(std::span<const Eigen::Vector3f> target_in, const IcpConfig& c) : impl_(std::make_unique<Impl>()) {
    auto& tgt = impl_->tgt;
    tgt = VoxelDownsample(target_in, c.voxel_m);
    // Cells of twice the correspondence distance; the normals' radius is at most that distance.
    const float normal_radius = static_cast<float>(std::min(2.5 * c.voxel_m, c.max_correspondence_m));
    impl_->grid = std::make_unique<Grid>(tgt, 2 * c.max_correspondence_m);
    const Grid& grid = *impl_->grid;
    std::vector<int> idx;
    // Target normals by PCA of the neighbours within 2.5 voxels (at most normal_neighbours nearest).
    auto& normals = impl_->normals;
    if (c.point_to_plane) {
        normals.resize(tgt.size(), Eigen::Vector3d::Zero());
        const std::size_t k = static_cast<std::size_t>(std::max(3, c.normal_neighbours));
        for (std::size_t i = 0; i < tgt.size(); ++i) {
            grid.Within(tgt[i], normal_radius, idx);
            if (idx.size() < 3) continue;
            if (idx.size() > k) {
                std::nth_element(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(k), idx.end(), [&](int a, int b) {
                    return (tgt[static_cast<std::size_t>(a)] - tgt[i]).squaredNorm() < (tgt[static_cast<std::size_t>(b)] - tgt[i]).squaredNorm();
                });
                idx.resize(k);
            }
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
}

IcpTarget::~IcpTarget() = default;
IcpTarget::IcpTarget(IcpTarget&&) noexcept = default;
std::size_t IcpTarget::size() const { return impl_->tgt.size(); }

IcpResult AlignIcp(std::span<const Eigen::Vector3f> source, std::span<const Eigen::Vector3f> target, const IcpConfig& c) {
    return AlignIcp(source, IcpTarget(target, c), c);
}

IcpResult AlignIcp(std::span<const Eigen::Vector3f> source_in, const IcpTarget& target, const IcpConfig& c) {
    IcpResult r;
    const auto src = VoxelDownsample(source_in, c.voxel_m);
    const auto& tgt = target.impl_->tgt;
    const auto& normals = target.impl_->normals;
    const Grid& grid = *target.impl_->grid;
    if (static_cast<int>(src.size()) < c.min_correspondences || static_cast<int>(tgt.size()) < c.min_correspondences) {
        r.status = IcpStatus::kTooFewPoints;
        return r;
    }
    const float max_r = static_cast<float>(c.max_correspondence_m);
    float d2f = 0;
    Isometry3d T = Isometry3d::Identity();
    int pairs = 0;
    double sse = 0;
    // Calls fn(p, q, j) for every source point p (moved by T) with a target point q = tgt[j]
    // within the pair distance; returns how many.
    const auto for_pairs = [&](const Isometry3d& T_now, auto&& fn) {
        int n = 0;
        for (const auto& s : src) {
            const Eigen::Vector3d p = T_now * s.cast<double>();
            const int nearest = grid.Nearest(p.cast<float>(), max_r, d2f);
            if (nearest < 0) continue;
            const std::size_t j = static_cast<std::size_t>(nearest);
            fn(p, tgt[j].cast<double>(), j);
            ++n;
        }
        return n;
    };
    for (int it = 0; it < c.max_iterations; ++it) {
        r.iterations = it + 1;
        Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
        Eigen::Vector3d mp = Eigen::Vector3d::Zero(), mq = Eigen::Vector3d::Zero();
        std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pp;
        sse = 0;
        pairs = for_pairs(T, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, std::size_t j) {
            if (c.point_to_plane) {
                const Eigen::Vector3d& n = normals[j];
                if (n.squaredNorm() < 0.5) return;  // no normal there: the pair counts, adds nothing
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
        });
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
    sse = 0;
    pairs = for_pairs(T, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, std::size_t j) {
        const double e = c.point_to_plane && normals[j].squaredNorm() > 0.5 ? (p - q).dot(normals[j]) : (p - q).norm();
        sse += e * e;
    });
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
