#include "percept/fall/Baseline.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/UnionFind.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace percept::fall {
namespace {

std::uint64_t Key(int x, int y, int z) {
    return (static_cast<std::uint64_t>(x + (1 << 20)) << 42) | (static_cast<std::uint64_t>(y + (1 << 20)) << 21) |
           static_cast<std::uint64_t>(z + (1 << 20));
}

}  // namespace

std::vector<BaselineCandidate> BaselineDetect(const FallResult& r, const BaselineConfig& c, const FallModel* forest) {
    PERCEPT_ENSURE(c.voxel_m > 0 && c.tolerance_m > 0, "baseline: voxel_m and tolerance_m must be > 0");
    PERCEPT_ENSURE(!forest || forest->kind() == ModelKind::kBaseline, "baseline: needs a baseline model, not a {} model",
                   ToString(forest->kind()));
    std::vector<BaselineCandidate> out;
    // Voxel grid: centroid per voxel.
    std::unordered_map<std::uint64_t, int> voxel_of;
    std::vector<Eigen::Vector3f> centroid;
    std::vector<Eigen::Vector3i> cell;
    std::vector<int> count;
    std::vector<int> point_voxel(r.points.size());
    const float inv = static_cast<float>(1.0 / c.voxel_m);
    for (std::size_t i = 0; i < r.points.size(); ++i) {
        const Eigen::Vector3f& p = r.points[i];
        const Eigen::Vector3i v((p * inv).array().floor().cast<int>());
        auto [it, fresh] = voxel_of.emplace(Key(v.x(), v.y(), v.z()), static_cast<int>(centroid.size()));
        if (fresh) centroid.emplace_back(Eigen::Vector3f::Zero()), cell.push_back(v), count.push_back(0);
        centroid[it->second] += p;
        ++count[it->second];
        point_voxel[i] = it->second;
    }
    for (std::size_t k = 0; k < centroid.size(); ++k) centroid[k] /= static_cast<float>(count[k]);
    // Euclidean clustering of the voxel centroids (neighbours within the 3x3x3 block suffice
    // while tolerance < 2 voxels; larger tolerances search further).
    const int reach = static_cast<int>(std::ceil(c.tolerance_m / c.voxel_m));
    const float tol2 = static_cast<float>(c.tolerance_m * c.tolerance_m);
    UnionFind sets(centroid.size());
    for (std::size_t k = 0; k < centroid.size(); ++k)
        for (int dx = -reach; dx <= reach; ++dx)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dz = -reach; dz <= reach; ++dz) {
                    const auto it = voxel_of.find(Key(cell[k].x() + dx, cell[k].y() + dy, cell[k].z() + dz));
                    if (it == voxel_of.end() || it->second <= static_cast<int>(k)) continue;
                    if ((centroid[it->second] - centroid[k]).squaredNorm() < tol2)
                        sets.Unite(static_cast<int>(k), it->second);
                }
    std::unordered_map<int, int> cluster_of;
    std::vector<int> voxels_in;
    for (std::size_t k = 0; k < centroid.size(); ++k) {
        auto [it, fresh] = cluster_of.emplace(sets.Find(static_cast<int>(k)), static_cast<int>(out.size()));
        if (fresh) out.emplace_back(), voxels_in.push_back(0);
        ++voxels_in[it->second];
    }
    for (std::size_t i = 0; i < r.points.size(); ++i)
        out[cluster_of[sets.Find(point_voxel[i])]].points.push_back(i);
    std::vector<BaselineCandidate> kept;
    std::vector<Eigen::Vector3f> pts;
    for (std::size_t k = 0; k < out.size(); ++k) {
        if (voxels_in[k] < c.min_voxels) continue;
        BaselineCandidate& b = out[k];
        pts.clear();
        for (std::size_t i : b.points) pts.push_back(r.points[i]);
        b.obb = FloorAlignedObb(pts);
        b.features = {static_cast<float>(b.obb.size.x()), static_cast<float>(b.obb.size.z()),
                      static_cast<float>(b.obb.size.y())};
        b.position = Eigen::Vector3d(b.obb.center.x(), b.obb.center.y(), 0);
        b.score = forest ? forest->Score(b.features) : std::numeric_limits<float>::quiet_NaN();
        b.accepted = !forest || b.score > c.min_confidence;
        kept.push_back(std::move(b));
    }
    return kept;
}

}  // namespace percept::fall
