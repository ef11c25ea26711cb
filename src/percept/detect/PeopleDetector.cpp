#include "percept/detect/PeopleDetector.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/UnionFind.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace percept::detect {
namespace {

constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
constexpr int kBias = 1 << 20;  // voxel indices are offset into 21 bits each

std::uint64_t Key(int ix, int iy, int iz) {
    return (std::uint64_t(ix + kBias) << 42) | (std::uint64_t(iy + kBias) << 21) | std::uint64_t(iz + kBias);
}

std::uint64_t Hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return k;
}

// One voxel: sums of its points in the ground frame (x, y on the floor, z = height).
struct Voxel {
    int ix, iy, iz;
    float sx = 0, sy = 0, sz = 0, top = -1e9f;
    int n = 0;
    Eigen::Vector3f Centroid() const { return {sx / n, sy / n, sz / n}; }
};

// What a head's sub-cluster accumulates (ground frame).
struct SubCluster {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), head_sum = Eigen::Vector3d::Zero();  // point sums
    int points = 0, voxels = 0, head_points = 0;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = Eigen::Vector2d::Constant(-1e9);  // footprint
    Eigen::Vector2d xy_sum = Eigen::Vector2d::Zero();  // of voxel centroids, for the footprint's spread
    Eigen::Matrix2d xy_sum2 = Eigen::Matrix2d::Zero();
};

}  // namespace

std::string_view ToString(DetectStatus s) {
    switch (s) {
        case DetectStatus::kOk: return "ok";
        case DetectStatus::kNoDepth: return "no valid depth";
        case DetectStatus::kNoFloor: return "no floor";
        case DetectStatus::kClutter: return "too many candidates (clutter)";
    }
    return "?";
}

struct PeopleDetector::Impl {
    GroundPlaneEstimator ground;
    // open-addressing hash: voxel key -> index into voxels
    std::vector<std::uint64_t> keys;
    std::vector<int> slots;
    std::vector<Voxel> voxels;
    UnionFind clusters;
    std::vector<int> parent, order, cluster_start;  // parent: each voxel's cluster root
    std::vector<Eigen::Vector3f> sample;
    std::vector<std::uint64_t> tall;  // (ix, iy) columns reaching above people
    std::vector<Voxel> scratch;       // the voxels kept by the density filter, before re-hashing
    std::vector<SubCluster> subs;     // per head of the cluster at hand
    std::vector<int> voxel_candidate;  // person_mask: each voxel's candidate (-1: none)
    std::vector<int> sub_candidate;    // per head of the cluster at hand: its candidate (-1: none)
    std::vector<int> sample_rows;

    explicit Impl(const GroundPlaneConfig& g) : ground(g) {}

    int Lookup(std::uint64_t k) const {
        const std::size_t mask = keys.size() - 1;
        for (std::size_t s = Hash(k) & mask;; s = (s + 1) & mask) {
            if (keys[s] == k) return slots[s];
            if (keys[s] == kEmpty) return -1;
        }
    }
    int Insert(std::uint64_t k, int ix, int iy, int iz) {
        const std::size_t mask = keys.size() - 1;
        for (std::size_t s = Hash(k) & mask;; s = (s + 1) & mask) {
            if (keys[s] == k) return slots[s];
            if (keys[s] == kEmpty) {
                if (voxels.size() * 2 >= keys.size()) return -2;  // full: caller grows
                keys[s] = k;
                slots[s] = static_cast<int>(voxels.size());
                voxels.push_back({ix, iy, iz});
                return slots[s];
            }
        }
    }
};

PeopleDetector::PeopleDetector(const Intrinsics& intrinsics, PeopleDetectorConfig config,
                               std::shared_ptr<const PersonClassifier> classifier)
    : intrinsics_(intrinsics), config_(config), classifier_(std::move(classifier)),
      impl_(std::make_unique<Impl>(config.ground)) {
    const auto& c = config_;
    PERCEPT_ENSURE(c.voxel_size_m > 0.005 && c.voxel_size_m < 1, "voxel_size_m must be in (0.005, 1), not {}",
                   c.voxel_size_m);
    PERCEPT_ENSURE(c.cluster_tolerance_m >= c.voxel_size_m, "cluster_tolerance_m must be at least the voxel size");
    PERCEPT_ENSURE(c.min_height_m > 0 && c.max_height_m > c.min_height_m, "person height limits [{}, {}] are invalid",
                   c.min_height_m, c.max_height_m);
    PERCEPT_ENSURE(c.min_width_m >= 0 && c.max_width_m > c.min_width_m, "person width limits are invalid");
    PERCEPT_ENSURE(c.min_points >= 1 && c.max_points >= c.min_points, "cluster point limits are invalid");
    PERCEPT_ENSURE(c.heads_min_distance_m > 0, "heads_min_distance_m must be positive");
    PERCEPT_ENSURE(intrinsics_.width() > 0 && intrinsics_.height() > 0, "the detector needs the depth intrinsics");
}

PeopleDetector::~PeopleDetector() = default;
PeopleDetector::PeopleDetector(PeopleDetector&&) noexcept = default;
PeopleDetector& PeopleDetector::operator=(PeopleDetector&&) noexcept = default;

DetectResult PeopleDetector::Detect(const PointCloud& cloud, const ByteImage* image,
                                    const std::optional<Plane>& ground) {
    DetectResult r;
    Impl& m = *impl_;
    const auto& c = config_;
    const std::size_t n = cloud.size();
    const int width = std::max(1, cloud.width());
    const float* X = cloud.x().data();
    const float* Y = cloud.y().data();
    const float* Z = cloud.z().data();
    const float max_range = static_cast<float>(c.max_range_m);

    // 1. Ground plane.
    std::size_t valid = 0;
    for (std::size_t i = 0; i < n; ++i) valid += std::isfinite(Z[i]) && Z[i] > 0 && Z[i] < max_range;
    r.valid_points = valid;
    if (n == 0 || valid < std::max<std::size_t>(100, static_cast<std::size_t>(c.min_valid_fraction * double(n)))) {
        r.status = DetectStatus::kNoDepth;
        return r;
    }
    if (ground) {
        r.plane = ground;
        r.ground = GroundStatus::kCalibrated;
    } else {
        m.sample.clear();
        m.sample_rows.clear();
        const int step = 3;
        for (int y = 0; y < cloud.height(); y += step)
            for (int x = 0; x < width; x += step) {
                const std::size_t i = std::size_t(y) * width + x;
                if (std::isfinite(Z[i]) && Z[i] > 0 && Z[i] < max_range && std::isfinite(X[i]) && std::isfinite(Y[i])) {
                    m.sample.emplace_back(X[i], Y[i], Z[i]);
                    m.sample_rows.push_back(y);
                }
            }
        r.ground = m.ground.Update(m.sample, m.sample_rows, cloud.height());
        if (r.ground == GroundStatus::kNoFloor) {
            r.status = DetectStatus::kNoFloor;
            return r;
        }
        r.plane = m.ground.plane();
    }
    if (!r.plane || !r.plane->normal.allFinite() || !std::isfinite(r.plane->d)) {
        r.status = DetectStatus::kNoFloor;
        return r;
    }

    // 2. The ground frame: e1, e2 on the floor (e1 along the camera's x), e3 = up.
    const Eigen::Vector3d e3 = r.plane->normal;
    Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - e3 * e3.x();
    if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitZ() - e3 * e3.z();
    e1.normalize();
    const Eigen::Vector3d e2 = e3.cross(e1);
    Eigen::Matrix3f R;  // rows: e1, e2, e3
    R.row(0) = e1.cast<float>().transpose();
    R.row(1) = e2.cast<float>().transpose();
    R.row(2) = e3.cast<float>().transpose();
    const float d = static_cast<float>(r.plane->d);
    const float inv_voxel = static_cast<float>(1.0 / c.voxel_size_m);
    const float low = static_cast<float>(c.ground_margin_m);
    const float high = static_cast<float>(c.max_height_m + 2 * c.voxel_size_m);  // above: cut (ceilings)

    // 3. Voxel grid of the points between the floor margin and the cut.
    const std::size_t want = std::max<std::size_t>(1 << 12, std::bit_ceil(valid / 4 + 1));
    if (m.keys.size() < want) {
        m.keys.assign(want, kEmpty);
        m.slots.assign(want, -1);
    } else {
        std::fill(m.keys.begin(), m.keys.end(), kEmpty);
    }
    m.voxels.clear();
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const float z = Z[i];
        if (!(z > 0 && z < max_range) || !std::isfinite(X[i]) || !std::isfinite(Y[i])) continue;
        const Eigen::Vector3f p(X[i], Y[i], z);
        const float h = R.row(2).dot(p) + d;
        if (h < low || h > high) continue;
        const float gx = R.row(0).dot(p), gy = R.row(1).dot(p);
        const int ix = static_cast<int>(std::floor(gx * inv_voxel)), iy = static_cast<int>(std::floor(gy * inv_voxel));
        const int iz = static_cast<int>(std::floor(h * inv_voxel));
        int v = m.Insert(Key(ix, iy, iz), ix, iy, iz);
        if (v == -2) {  // the table is half full: grow and re-insert
            std::vector<Voxel> old = std::move(m.voxels);
            m.keys.assign(m.keys.size() * 2, kEmpty);
            m.slots.assign(m.keys.size(), -1);
            m.voxels.clear();
            for (const auto& o : old) m.voxels[static_cast<std::size_t>(m.Insert(Key(o.ix, o.iy, o.iz), o.ix, o.iy, o.iz))] = o;
            v = m.Insert(Key(ix, iy, iz), ix, iy, iz);
        }
        Voxel& vx = m.voxels[static_cast<std::size_t>(v)];
        vx.sx += gx;
        vx.sy += gy;
        vx.sz += h;
        vx.top = std::max(vx.top, h);
        ++vx.n;
        ++kept;
    }
    r.kept_points = kept;
    // Columns that reach above any person are structure (walls, tall shelves, doors): their
    // voxels go, so that people next to them (and the flying pixels in between) stay apart.
    const float structure = static_cast<float>(c.max_height_m + c.voxel_size_m);
    const bool remove_structure = c.remove_structure;
    m.tall.clear();
    if (remove_structure)
        for (const auto& v : m.voxels)
            if (v.top > structure) m.tall.push_back((std::uint64_t(v.ix + kBias) << 21) | std::uint64_t(v.iy + kBias));
    std::sort(m.tall.begin(), m.tall.end());
    const auto is_structure = [&](const Voxel& v) {
        return remove_structure &&
               std::binary_search(m.tall.begin(), m.tall.end(), (std::uint64_t(v.ix + kBias) << 21) | std::uint64_t(v.iy + kBias));
    };
    // Sparse voxels are flying pixels (mixed depth at object edges) or noise: a surface facing
    // the camera puts (voxel * f / range)^2 pixels into a voxel. Left in, chains of them join
    // people to the walls behind them.
    {
        const double f = 0.5 * (intrinsics_.fx() + intrinsics_.fy());
        std::size_t w = 0;
        for (const auto& v : m.voxels) {
            const Eigen::Vector3f cen = v.Centroid();
            const double range = std::max(0.3, std::sqrt(double(cen.x()) * cen.x() + double(cen.y()) * cen.y() +
                                                         (cen.z() - double(d)) * (cen.z() - double(d))));
            const double expected = std::pow(c.voxel_size_m * f / range, 2);
            if (v.n >= std::max(1.0, c.min_voxel_density * expected) && !is_structure(v)) m.voxels[w++] = v;
        }
        m.voxels.resize(w);
        std::fill(m.keys.begin(), m.keys.end(), kEmpty);
        m.scratch.swap(m.voxels);  // both keep their capacity from frame to frame
        m.voxels.clear();
        for (const auto& v : m.scratch) m.voxels[static_cast<std::size_t>(m.Insert(Key(v.ix, v.iy, v.iz), v.ix, v.iy, v.iz))] = v;
    }
    r.voxels = m.voxels.size();
    const int nv = static_cast<int>(m.voxels.size());

    // 4. Euclidean clustering of the voxel centroids (union-find over neighbouring cells).
    m.clusters.Reset(static_cast<std::size_t>(nv));
    const int reach = static_cast<int>(std::ceil(c.cluster_tolerance_m * inv_voxel));
    const float tol2 = static_cast<float>(c.cluster_tolerance_m * c.cluster_tolerance_m);
    for (int a = 0; a < nv; ++a) {
        const Voxel& va = m.voxels[static_cast<std::size_t>(a)];
        const Eigen::Vector3f ca = va.Centroid();
        for (int dx = 0; dx <= reach; ++dx)
            for (int dy = (dx == 0 ? 0 : -reach); dy <= reach; ++dy)
                for (int dz = (dx == 0 && dy == 0 ? 1 : -reach); dz <= reach; ++dz) {
                    const int b = m.Lookup(Key(va.ix + dx, va.iy + dy, va.iz + dz));
                    if (b < 0) continue;
                    if ((m.voxels[static_cast<std::size_t>(b)].Centroid() - ca).squaredNorm() > tol2) continue;
                    m.clusters.Unite(a, b);
                }
    }
    // Voxels ordered by cluster.
    m.order.resize(static_cast<std::size_t>(nv));
    std::iota(m.order.begin(), m.order.end(), 0);
    m.parent.resize(static_cast<std::size_t>(nv));
    for (int a = 0; a < nv; ++a) m.parent[static_cast<std::size_t>(a)] = m.clusters.Find(a);
    std::sort(m.order.begin(), m.order.end(), [&](int a, int b) {
        return m.parent[static_cast<std::size_t>(a)] < m.parent[static_cast<std::size_t>(b)];
    });

    // 5. Per cluster: head-based sub-clustering on its height map, size limits.
    const float head_r = static_cast<float>(c.heads_min_distance_m);
    const float shoulder_r = static_cast<float>(2 * c.heads_min_distance_m);
    const Isometry3d T_cam_ground = [&] {
        Isometry3d T = Isometry3d::Identity();
        T.linear() = R.cast<double>().transpose();
        T.translation() = -e3 * r.plane->d;
        return T;
    }();
    const auto to_cam = [&](double gx, double gy, double h) { return T_cam_ground * Eigen::Vector3d(gx, gy, h); };
    std::vector<std::pair<float, int>> columns;  // (height of its highest point, voxel) of every voxel of a cluster
    std::vector<int> heads;
    if (c.person_mask) m.voxel_candidate.assign(static_cast<std::size_t>(nv), -1);
    for (int s = 0; s < nv;) {
        int e = s;
        const int root = m.parent[static_cast<std::size_t>(m.order[static_cast<std::size_t>(s)])];
        while (e < nv && m.parent[static_cast<std::size_t>(m.order[static_cast<std::size_t>(e)])] == root) ++e;
        const int size = e - s;
        const int first = s;
        s = e;
        ++r.clusters;
        if (size < c.min_points || size > c.max_points) continue;
        // Every voxel of the cluster with the height of its highest point (sorted highest first below).
        columns.clear();
        for (int k = first; k < e; ++k) {
            const Voxel& v = m.voxels[static_cast<std::size_t>(m.order[static_cast<std::size_t>(k)])];
            columns.emplace_back(v.top, m.order[static_cast<std::size_t>(k)]);
        }
        float cluster_top = -1e9f;
        for (const auto& col : columns) cluster_top = std::max(cluster_top, col.first);
        if (cluster_top < c.min_height_m) continue;
        std::sort(columns.begin(), columns.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        // Heads: voxels that are the highest within head_r horizontally and not near a higher head.
        heads.clear();
        for (const auto& [top, vi] : columns) {
            if (top < c.min_height_m) break;
            const Eigen::Vector3f cv = m.voxels[static_cast<std::size_t>(vi)].Centroid();
            bool ok = true;
            for (int h : heads) {
                const Voxel& vh = m.voxels[static_cast<std::size_t>(h)];
                const float dd = (vh.Centroid().head<2>() - cv.head<2>()).squaredNorm();
                // Too close to a higher head; or near one and much lower: a shoulder or a hand.
                if (dd < head_r * head_r || (dd < shoulder_r * shoulder_r && vh.top - top > c.head_drop_m)) {
                    ok = false;
                    break;
                }
            }
            if (ok) heads.push_back(vi);
            if (heads.size() > 64) break;
        }
        // Each voxel to its horizontally nearest head.
        const std::size_t nh = heads.size();
        m.subs.assign(nh, SubCluster{});
        for (int k = first; k < e; ++k) {
            const Voxel& v = m.voxels[static_cast<std::size_t>(m.order[static_cast<std::size_t>(k)])];
            const Eigen::Vector3f cv = v.Centroid();
            std::size_t best = 0;
            float bd = std::numeric_limits<float>::max();
            for (std::size_t h = 0; h < nh; ++h) {
                const float dd = (m.voxels[static_cast<std::size_t>(heads[h])].Centroid().head<2>() - cv.head<2>()).squaredNorm();
                if (dd < bd) {
                    bd = dd;
                    best = h;
                }
            }
            SubCluster& sc = m.subs[best];
            if (c.person_mask) m.voxel_candidate[static_cast<std::size_t>(m.order[static_cast<std::size_t>(k)])] = static_cast<int>(best);
            const Eigen::Vector3d sums(v.sx, v.sy, v.sz);
            const Eigen::Vector2d q = cv.head<2>().cast<double>();
            sc.sum += sums;
            sc.points += v.n;
            ++sc.voxels;
            sc.lo = sc.lo.cwiseMin(q);
            sc.hi = sc.hi.cwiseMax(q);
            sc.xy_sum += q;
            sc.xy_sum2 += q * q.transpose();
            if (v.top > m.voxels[static_cast<std::size_t>(heads[best])].top - c.head_depth_m) {
                sc.head_sum += sums;
                sc.head_points += v.n;
            }
        }
        m.sub_candidate.assign(nh, -1);
        for (std::size_t h = 0; h < nh; ++h) {
            const SubCluster& sc = m.subs[h];
            const double top = m.voxels[static_cast<std::size_t>(heads[h])].top;
            const double width_m = (sc.hi - sc.lo).maxCoeff() + c.voxel_size_m;
            // Thickness: the spread of the footprint across its main direction. A person's
            // visible surface is curved (the torso alone is ~0.2 m deep); a wall, a door or a
            // panel is flat.
            const double vn = std::max(1, sc.voxels);
            const Eigen::Vector2d mean_xy = sc.xy_sum / vn;
            const Eigen::Matrix2d cov = sc.xy_sum2 / vn - mean_xy * mean_xy.transpose();
            const double thickness_m = std::sqrt(std::max(
                0.0, 0.5 * (cov.trace() - std::sqrt(std::pow(cov(0, 0) - cov(1, 1), 2) + 4 * cov(0, 1) * cov(0, 1)))));
            if (sc.voxels < c.min_points || top < c.min_height_m || top > c.max_height_m ||
                width_m < c.min_width_m || width_m > c.max_width_m || thickness_m < c.min_thickness_m) {
                ++r.rejected_size;
                continue;
            }
            const Eigen::Vector3d centroid = sc.sum / sc.points;
            const Eigen::Vector3d head = sc.head_sum / std::max(1, sc.head_points);
            Candidate cand;
            cand.detection.centroid_cam = to_cam(centroid.x(), centroid.y(), centroid.z());
            cand.detection.top_cam = to_cam(head.x(), head.y(), top);
            cand.detection.height_m = top;
            const Eigen::Vector3d bottom = to_cam(head.x(), head.y(), 0.0);
            if (cand.detection.top_cam.z() <= 0.05 || bottom.z() <= 0.05 || cand.detection.centroid_cam.z() <= 0.05) {
                ++r.rejected_size;  // behind the camera: cannot be a seen person
                continue;
            }
            cand.window.top = intrinsics_.Project(cand.detection.top_cam);
            cand.window.bottom = intrinsics_.Project(bottom);
            cand.window.centre = intrinsics_.Project(cand.detection.centroid_cam);
            m.sub_candidate[h] = static_cast<int>(r.candidates.size());
            r.candidates.push_back(cand);
        }
        if (c.person_mask)  // head index -> candidate index, for this cluster's voxels
            for (int k = first; k < e; ++k) {
                int& vc = m.voxel_candidate[static_cast<std::size_t>(m.order[static_cast<std::size_t>(k)])];
                vc = vc >= 0 ? m.sub_candidate[static_cast<std::size_t>(vc)] : -1;
            }
    }

    // 6. The person classifier on each candidate's window.
    if (r.candidates.size() > c.max_candidates) {
        r.status = DetectStatus::kClutter;
        return r;
    }
    const bool classify = classifier_ && image && !image->empty();
    const double sx = image ? double(image->width()) / intrinsics_.width() : 1.0;
    const double sy = image ? double(image->height()) / intrinsics_.height() : 1.0;
    for (auto& cand : r.candidates) {
        cand.window.top = {cand.window.top.x() * sx, cand.window.top.y() * sy};
        cand.window.bottom = {cand.window.bottom.x() * sx, cand.window.bottom.y() * sy};
        cand.window.centre = {cand.window.centre.x() * sx, cand.window.centre.y() * sy};
        if (classify) {
            cand.confidence = classifier_->Evaluate(*image, cand.window);
            cand.accepted = std::isfinite(cand.confidence) && cand.confidence >= c.min_confidence;
            if (!cand.accepted) ++r.rejected_classifier;
        } else {
            cand.confidence = std::numeric_limits<float>::quiet_NaN();
            cand.accepted = true;
        }
        cand.detection.confidence = cand.confidence;
        if (cand.accepted) r.people.push_back(cand.detection);
    }
    if (c.person_mask) {
        // Candidate -> 1 + index among the accepted people; then every point through its voxel.
        std::vector<std::uint8_t> person_of(r.candidates.size(), 0);
        std::uint8_t next = 0;
        for (std::size_t k = 0; k < r.candidates.size(); ++k)
            if (r.candidates[k].accepted && next < 255) person_of[k] = ++next;
        r.mask.Resize(cloud.width(), std::max(1, cloud.height()));
        r.mask.Fill(0);
        const int iz_low = static_cast<int>(std::floor(low * inv_voxel));
        for (std::size_t i = 0; i < n && i < r.mask.size(); ++i) {
            const float z = Z[i];
            if (!(z > 0 && z < max_range) || !std::isfinite(X[i]) || !std::isfinite(Y[i])) continue;
            const Eigen::Vector3f p(X[i], Y[i], z);
            const float h = R.row(2).dot(p) + d;
            if (h > high || h < 0.02f) continue;  // the floor itself stays out
            const float gx = R.row(0).dot(p), gy = R.row(1).dot(p);
            const int ix = static_cast<int>(std::floor(gx * inv_voxel)), iy = static_cast<int>(std::floor(gy * inv_voxel));
            // Below the floor margin (feet): the lowest kept voxel of the same column.
            const int iz = h < low ? iz_low : static_cast<int>(std::floor(h * inv_voxel));
            const int v = m.Lookup(Key(ix, iy, iz));
            if (v < 0) continue;
            const int cand = m.voxel_candidate[static_cast<std::size_t>(v)];
            if (cand >= 0) r.mask.data()[i] = person_of[static_cast<std::size_t>(cand)];
        }
    }
    return r;
}

}  // namespace percept::detect
