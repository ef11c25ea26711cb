#include "percept/fall/FallDetector.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Random.hpp"
#include "percept/core/Ransac.hpp"
#include "percept/core/UnionFind.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <Eigen/Dense>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

namespace percept::fall {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// z = a x + b y + c in the floor frame.
struct FloorFit {
    FloorFit() = default;
    FloorFit(double a_, double b_, double c_) : a(a_), b(b_), c(c_), inv_norm(1.0 / std::sqrt(a * a + b * b + 1)) {}
    double a = 0, b = 0, c = 0, inv_norm = 1;
    double Height(const Eigen::Vector3f& p) const { return (p.z() - (a * p.x() + b * p.y() + c)) * inv_norm; }
};

std::optional<FloorFit> LeastSquares(const std::vector<Eigen::Vector3f>& pts, const std::vector<int>& idx) {
    if (idx.size() < 3) return std::nullopt;
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    for (int i : idx) {
        const Eigen::Vector3d r(pts[i].x(), pts[i].y(), 1.0);
        ata += r * r.transpose();
        atb += r * pts[i].z();
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
    if (ldlt.info() != Eigen::Success) return std::nullopt;
    const Eigen::Vector3d s = ldlt.solve(atb);
    if (!s.allFinite()) return std::nullopt;
    return FloorFit(s[0], s[1], s[2]);
}

// A plane tilted at most floor_max_tilt_deg from the prior that passes within floor_search_m of
// the prior floor under the camera (`at`: the camera's x, y in the floor frame; the offset at
// the frame's origin would grow with the distance to it under any tilt).
bool Plausible(const FloorFit& f, const FallDetectorConfig& c, const Eigen::Vector2f& at) {
    const double tilt = std::atan(std::hypot(f.a, f.b)) * 180 / M_PI;
    return tilt <= c.floor_max_tilt_deg && std::abs(f.a * at.x() + f.b * at.y() + f.c) <= c.floor_search_m;
}

}  // namespace

std::vector<Eigen::Vector3f> ClusterToFloorFrame(std::span<const Eigen::Vector3f> points, bool already_floor_frame) {
    std::vector<Eigen::Vector3f> in;
    for (const auto& p : points)
        if (p.allFinite()) in.push_back(p);
    if (in.empty()) return in;
    // The floor: just below the lowest points, robust to a few strays (0.5 %).
    std::vector<float> down;
    down.reserve(in.size());
    for (const auto& p : in) down.push_back(already_floor_frame ? -p.z() : p.y());
    const std::size_t k = down.size() * 995 / 1000;
    std::nth_element(down.begin(), down.begin() + static_cast<std::ptrdiff_t>(k), down.end());
    const float floor_down = down[k] + 0.01f;
    std::vector<Eigen::Vector3f> out;
    out.reserve(in.size());
    for (const auto& p : in)
        out.push_back(already_floor_frame ? Eigen::Vector3f(p.x(), p.y(), p.z() + floor_down)
                                          : Eigen::Vector3f(p.z(), -p.x(), floor_down - p.y()));
    return out;
}

std::string_view ToString(FallStatus s) {
    switch (s) {
        case FallStatus::kOk: return "ok";
        case FallStatus::kNoDepth: return "no valid depth";
        case FallStatus::kNoFloor: return "no floor";
    }
    return "?";
}

std::size_t FallResult::Detections() const {
    return static_cast<std::size_t>(
        std::count_if(candidates.begin(), candidates.end(), [](const FallCandidate& c) { return c.accepted; }));
}

struct FallDetector::Impl {
    std::vector<Eigen::Vector3f> pts;  // floor frame, decimated valid points in the ROI band
    std::vector<int> pix;
    std::vector<int> grid;  // decimated image -> index into pts, -1
    std::vector<int> near_idx, far_idx, roi;
    std::vector<float> mean_dist, dist;
    XorShift64 rng;
    Eigen::Vector2f cam_xy = Eigen::Vector2f::Zero();  // the camera in the floor frame, this frame

    std::optional<FloorFit> Ransac(const std::vector<int>& cand, const FallDetectorConfig& c) {
        if (cand.size() < c.floor_min_points) return std::nullopt;
        // Inliers are counted on at most 1000 of the candidates.
        const std::size_t step = std::max<std::size_t>(1, cand.size() / 1000);
        const std::optional<FloorFit> best = RansacThreePoint<FloorFit>(
            cand.size(), c.floor_iterations, step, rng,
            [&](std::size_t i0, std::size_t i1, std::size_t i2) -> std::optional<FloorFit> {
                const Eigen::Vector3f& p0 = pts[cand[i0]];
                const Eigen::Vector3f n = (pts[cand[i1]] - p0).cross(pts[cand[i2]] - p0);
                if (std::abs(n.z()) < 1e-6f) return std::nullopt;
                const double a = -n.x() / n.z(), b = -n.y() / n.z();
                const FloorFit f(a, b, p0.z() - a * p0.x() - b * p0.y());
                if (!Plausible(f, c, cam_xy)) return std::nullopt;
                return f;
            },
            [&](const FloorFit& f, std::size_t k) { return std::abs(f.Height(pts[cand[k]])) < c.floor_threshold_m; });
        if (!best) return std::nullopt;
        std::vector<int> inliers;
        for (int i : cand)
            if (std::abs(best->Height(pts[i])) < c.floor_threshold_m) inliers.push_back(i);
        if (inliers.size() < c.floor_min_points / 2) return std::nullopt;
        auto refined = LeastSquares(pts, inliers);
        if (refined && Plausible(*refined, c, cam_xy)) return refined;
        return best;
    }

    std::optional<FloorFit> PclPlane(const std::vector<int>& cand, const FallDetectorConfig& c) {
        if (cand.size() < c.floor_min_points) return std::nullopt;
        pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
        cloud->reserve(cand.size());
        for (int i : cand) cloud->push_back(pcl::PointXYZ(pts[i].x(), pts[i].y(), pts[i].z()));
        pcl::SACSegmentation<pcl::PointXYZ> seg;
        seg.setModelType(pcl::SACMODEL_PLANE);
        seg.setMethodType(pcl::SAC_RANSAC);
        seg.setDistanceThreshold(c.floor_threshold_m);
        seg.setInputCloud(cloud);
        pcl::PointIndices inliers;
        pcl::ModelCoefficients coef;
        seg.segment(inliers, coef);
        if (inliers.indices.empty() || coef.values.size() != 4 || std::abs(coef.values[2]) < 1e-6f) return std::nullopt;
        const double cz = coef.values[2];
        const FloorFit f(-coef.values[0] / cz, -coef.values[1] / cz, -coef.values[3] / cz);
        if (!Plausible(f, c, cam_xy)) return std::nullopt;
        return f;
    }

    // Organized statistical outlier removal on the decimated grid: marks roi entries to drop
    // with -1. Returns the number removed.
    std::size_t Sor(const FallDetectorConfig& c, int s, int gw, int gh) {
        const std::size_t k = static_cast<std::size_t>(std::max(3, c.sor_neighbours / (s * s)));
        // The smallest window holding 2k candidates besides the point itself.
        int r = 1;
        while ((2 * r + 1) * (2 * r + 1) - 1 < static_cast<int>(2 * k)) ++r;
        // The ROI points on the decimated image grid (NaN elsewhere), read row by row.
        const float nan = std::numeric_limits<float>::quiet_NaN();
        gpts.assign(static_cast<std::size_t>(gw) * gh, Eigen::Vector3f(nan, nan, nan));
        for (int i : roi) gpts[static_cast<std::size_t>(pix_grid_v[i]) * gw + pix_grid_u[i]] = pts[i];
        mean_dist.assign(roi.size(), std::numeric_limits<float>::infinity());
        dist.resize(k);
        double sum = 0, sq = 0;
        std::size_t n = 0;
        for (std::size_t j = 0; j < roi.size(); ++j) {
            const int i = roi[j];
            const int gu = pix_grid_u[i], gv = pix_grid_v[i];
            const Eigen::Vector3f p = pts[i];
            // The k smallest squared distances, kept sorted (k is small: insertion beats a select).
            std::size_t cnt = 0, kept = 0;
            float* best = dist.data();
            const int u0 = std::max(0, gu - r), u1 = std::min(gw - 1, gu + r);
            for (int v = std::max(0, gv - r); v <= std::min(gh - 1, gv + r); ++v) {
                const Eigen::Vector3f* row = gpts.data() + static_cast<std::size_t>(v) * gw;
                for (int u = u0; u <= u1; ++u) {
                    const float d2 = (row[u] - p).squaredNorm();
                    if (!(d2 > 0)) continue;  // NaN (no point) and the point itself
                    ++cnt;
                    if (kept == k && d2 >= best[k - 1]) continue;
                    std::size_t pos = kept < k ? kept++ : k - 1;
                    while (pos > 0 && best[pos - 1] > d2) best[pos] = best[pos - 1], --pos;
                    best[pos] = d2;
                }
            }
            if (cnt < 3) continue;  // isolated: infinite mean distance
            float m = 0;
            for (std::size_t a = 0; a < kept; ++a) m += std::sqrt(best[a]);
            m /= static_cast<float>(kept);
            mean_dist[j] = m;
            sum += m, sq += double(m) * m, ++n;
        }
        if (n == 0) {
            const std::size_t all = roi.size();
            roi.clear();
            return all;
        }
        const double mu = sum / n, sd = std::sqrt(std::max(0.0, sq / n - mu * mu));
        const double limit = mu + c.sor_std_mul * sd;
        std::size_t removed = 0, w = 0;
        for (std::size_t j = 0; j < roi.size(); ++j) {
            if (mean_dist[j] <= limit) roi[w++] = roi[j];
            else ++removed;
        }
        roi.resize(w);
        return removed;
    }

    std::size_t PclSor(const FallDetectorConfig& c) {
        pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
        cloud->reserve(roi.size());
        for (int i : roi) cloud->push_back(pcl::PointXYZ(pts[i].x(), pts[i].y(), pts[i].z()));
        pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
        sor.setInputCloud(cloud);
        sor.setMeanK(c.sor_neighbours);
        sor.setStddevMulThresh(c.sor_std_mul);
        pcl::Indices keep;
        sor.filter(keep);
        std::vector<int> out;
        out.reserve(keep.size());
        for (auto k : keep) out.push_back(roi[static_cast<std::size_t>(k)]);
        const std::size_t removed = roi.size() - out.size();
        roi.swap(out);
        return removed;
    }

    std::vector<int> pix_grid_u, pix_grid_v;
    std::vector<Eigen::Vector3f> gpts;
};

FallDetector::FallDetector(FallDetectorConfig config, std::shared_ptr<const FallModel> patch_model,
                           std::shared_ptr<const FallModel> cluster_model)
    : config_(config), patch_model_(std::move(patch_model)), cluster_model_(std::move(cluster_model)),
      impl_(std::make_unique<Impl>()) {
    const auto& c = config_;
    PERCEPT_ENSURE(c.roi_height_m > 0 && c.max_range_m > 0, "fall detector: roi_height_m and max_range_m must be > 0");
    PERCEPT_ENSURE(c.floor_threshold_m > 0 && c.floor_search_m > c.floor_threshold_m && c.floor_split_m > 0,
                   "fall detector: need 0 < floor_threshold_m < floor_search_m and floor_split_m > 0");
    PERCEPT_ENSURE(c.stride >= 1 && c.stride <= 8, "fall detector: stride must be in 1..8, not {}", c.stride);
    PERCEPT_ENSURE(c.max_pitch_deg >= 0 && c.max_pitch_deg < 45, "fall detector: max_pitch_deg must be in [0, 45)");
    PERCEPT_ENSURE(c.sor_neighbours >= 1, "fall detector: sor_neighbours must be >= 1");
    PERCEPT_ENSURE(c.voxel_m > 0 && c.seed_m >= c.voxel_m, "fall detector: need 0 < voxel_m <= seed_m");
    PERCEPT_ENSURE(c.cluster_tolerance_m > 0, "fall detector: cluster_tolerance_m must be > 0");
    PERCEPT_ENSURE(!patch_model_ || patch_model_->kind() == ModelKind::kPatch,
                   "fall detector: classifier 1 must be a patch model, not a {} model", ToString(patch_model_->kind()));
    PERCEPT_ENSURE(!cluster_model_ || cluster_model_->kind() == ModelKind::kCluster,
                   "fall detector: classifier 2 must be a cluster model, not a {} model",
                   ToString(cluster_model_->kind()));
}

FallDetector::~FallDetector() = default;
FallDetector::FallDetector(FallDetector&&) noexcept = default;
FallDetector& FallDetector::operator=(FallDetector&&) noexcept = default;

FallResult FallDetector::Detect(const PointCloud& cloud, const Isometry3d& T_floor_cam) {
    FallResult r = Segment(cloud, T_floor_cam);
    Classify(r);
    return r;
}

FallResult FallDetector::Segment(const PointCloud& cloud, const Isometry3d& T_floor_cam) {
    const FallDetectorConfig& c = config_;
    Impl& m = *impl_;
    FallResult r;
    auto t0 = Clock::now();
    const int W = std::max(1, cloud.width()), H = std::max(1, cloud.height());
    const int s = c.pcl_stages ? 1 : c.stride;
    const int gw = (W + s - 1) / s, gh = (H + s - 1) / s;
    m.pts.clear(), m.pix.clear(), m.pix_grid_u.clear(), m.pix_grid_v.clear();
    const std::size_t cap = static_cast<std::size_t>(gw) * gh;
    m.pts.reserve(cap), m.pix.reserve(cap), m.pix_grid_u.reserve(cap), m.pix_grid_v.reserve(cap);
    m.grid.assign(static_cast<std::size_t>(gw) * gh, -1);
    const Eigen::Isometry3f T = T_floor_cam.cast<float>();
    const Eigen::Vector3f cam = T.translation();
    // The band kept around the prior floor: wide enough for a camera pitched or rolled by
    // max_pitch_deg against it (the fitted planes decide what is floor and what is in the ROI).
    const float margin = static_cast<float>(c.max_range_m * std::tan(c.max_pitch_deg * M_PI / 180));
    const float zmax = static_cast<float>(c.roi_height_m + 0.3) + margin;
    const float zmin = -static_cast<float>(c.floor_search_m) - margin;
    const float max_range2 = static_cast<float>(c.max_range_m * c.max_range_m);
    const auto xs = cloud.x(), ys = cloud.y(), zs = cloud.z();
    if (!cloud.empty()) {
        for (int v = 0; v < H; v += s)
            for (int u = 0; u < W; u += s) {
                const std::size_t i = static_cast<std::size_t>(v) * W + u;
                if (i >= cloud.size()) break;
                const Eigen::Vector3f p(xs[i], ys[i], zs[i]);
                if (!p.allFinite()) continue;
                ++r.valid_points;
                if (p.squaredNorm() > max_range2) continue;
                const Eigen::Vector3f q = T * p;
                if (!(q.z() >= zmin && q.z() <= zmax)) continue;
                m.grid[static_cast<std::size_t>(v / s) * gw + u / s] = static_cast<int>(m.pts.size());
                m.pts.push_back(q);
                m.pix.push_back(static_cast<int>(i));
                m.pix_grid_u.push_back(u / s), m.pix_grid_v.push_back(v / s);
            }
    }
    if (r.valid_points == 0) {
        r.status = FallStatus::kNoDepth;
        r.times.preprocess_ms = MsSince(t0);
        return r;
    }
    // Two floor planes (Sec. 6.2.1). The near half's candidates lie near the prior floor; the
    // far half's near the near plane when there is one (a tilt of the prior grows with range).
    m.near_idx.clear(), m.far_idx.clear();
    m.cam_xy = cam.head<2>();
    const float split2 = static_cast<float>(c.floor_split_m * c.floor_split_m);
    for (std::size_t i = 0; i < m.pts.size(); ++i) {
        const Eigen::Vector3f& q = m.pts[i];
        if (std::abs(q.z()) >= c.floor_search_m) continue;
        if ((q.head<2>() - cam.head<2>()).squaredNorm() < split2) m.near_idx.push_back(static_cast<int>(i));
    }
    m.rng = XorShift64(0x9E3779B97F4A7C15ull);  // the same hypotheses for the same frame
    std::optional<FloorFit> near = c.pcl_stages ? m.PclPlane(m.near_idx, c) : m.Ransac(m.near_idx, c);
    for (std::size_t i = 0; i < m.pts.size(); ++i) {
        const Eigen::Vector3f& q = m.pts[i];
        if ((q.head<2>() - cam.head<2>()).squaredNorm() < split2) continue;
        if (std::abs(near ? near->Height(q) : q.z()) < c.floor_search_m) m.far_idx.push_back(static_cast<int>(i));
    }
    std::optional<FloorFit> far = c.pcl_stages ? m.PclPlane(m.far_idx, c) : m.Ransac(m.far_idx, c);
    r.near_floor = near.has_value(), r.far_floor = far.has_value();
    if (!near && !far) {
        r.status = FallStatus::kNoFloor;
        r.times.preprocess_ms = MsSince(t0);
        return r;
    }
    if (!near) near = far;
    if (!far) far = near;
    // Each ROI point moves into the frame of the plane that covers it: rotated so that the
    // plane's normal is z, about the plane's point under the camera, which stays where it is;
    // its z is then its height above that plane. Heights, normal angles and boxes are so taken
    // against the fitted floor, not the prior (2 degrees of robot pitch move the prior's
    // heights 14 cm at 4 m), and horizontal positions move by millimetres.
    struct PlaneFrame {
        Eigen::Matrix3f R;
        Eigen::Vector3f pivot, to;
    };
    auto frame_of = [&](const FloorFit& f) {
        const Eigen::Vector3f n = Eigen::Vector3f(float(-f.a), float(-f.b), 1.f).normalized();
        PlaneFrame pf;
        pf.R = Eigen::Quaternionf::FromTwoVectors(n, Eigen::Vector3f::UnitZ()).toRotationMatrix();
        pf.pivot = Eigen::Vector3f(cam.x(), cam.y(), float(f.a * cam.x() + f.b * cam.y() + f.c));
        pf.to = Eigen::Vector3f(cam.x(), cam.y(), 0.f);
        return pf;
    };
    const PlaneFrame near_frame = frame_of(*near), far_frame = frame_of(*far);
    m.roi.clear();
    for (std::size_t i = 0; i < m.pts.size(); ++i) {
        const Eigen::Vector3f& q = m.pts[i];
        const bool is_near = (q.head<2>() - cam.head<2>()).squaredNorm() < split2;
        const double h = (is_near ? *near : *far).Height(q);
        if (h < c.floor_threshold_m) {
            r.floor_points += h > -c.floor_threshold_m;
            continue;
        }
        if (h > c.roi_height_m) continue;
        const PlaneFrame& pf = is_near ? near_frame : far_frame;
        m.pts[i] = pf.R * (q - pf.pivot) + pf.to;
        m.roi.push_back(static_cast<int>(i));
    }
    r.times.floor_ms = MsSince(t0);
    const auto t_sor = Clock::now();
    r.outliers = c.pcl_stages ? m.PclSor(c) : m.Sor(c, s, gw, gh);
    r.times.outliers_ms = MsSince(t_sor);
    r.roi_points = m.roi.size();
    r.times.preprocess_ms = MsSince(t0);
    Oversegment(r);
    return r;
}

FallResult FallDetector::SegmentPoints(std::span<const Eigen::Vector3f> points) {
    Impl& m = *impl_;
    FallResult r;
    m.pts.clear(), m.pix.clear(), m.roi.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!points[i].allFinite()) continue;
        ++r.valid_points;
        m.roi.push_back(static_cast<int>(m.pts.size()));
        m.pts.push_back(points[i]);
        m.pix.push_back(static_cast<int>(i));
    }
    if (r.valid_points == 0) r.status = FallStatus::kNoDepth;
    r.roi_points = m.roi.size();
    Oversegment(r);
    return r;
}

void FallDetector::Oversegment(FallResult& r) {
    const FallDetectorConfig& c = config_;
    Impl& m = *impl_;
    if (m.roi.size() < static_cast<std::size_t>(std::max(10, c.min_patch_points))) return;
    // VCCS supervoxels (Sec. 6.2.1).
    auto t0 = Clock::now();
    pcl::PointCloud<pcl::PointXYZ>::Ptr input(new pcl::PointCloud<pcl::PointXYZ>);
    input->reserve(m.roi.size());
    for (int i : m.roi) input->push_back(pcl::PointXYZ(m.pts[i].x(), m.pts[i].y(), m.pts[i].z()));
    pcl::SupervoxelClustering<pcl::PointXYZ> sv(static_cast<float>(c.voxel_m), static_cast<float>(c.seed_m));
    sv.setUseSingleCameraTransform(false);
    sv.setInputCloud(input);
    sv.setColorImportance(static_cast<float>(c.color_importance));
    sv.setSpatialImportance(static_cast<float>(c.spatial_importance));
    sv.setNormalImportance(static_cast<float>(c.normal_importance));
    std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZ>::Ptr> supervoxels;
    sv.extract(supervoxels);
    r.times.supervoxels_ms = MsSince(t0);

    // Group the points by patch, then the patch features.
    t0 = Clock::now();
    const pcl::PointCloud<pcl::PointXYZL>::Ptr labeled = sv.getLabeledCloud();
    std::uint32_t max_label = 0;
    for (const auto& p : labeled->points) max_label = std::max(max_label, p.label);
    std::vector<std::size_t> count(static_cast<std::size_t>(max_label) + 1, 0);
    for (const auto& p : labeled->points) ++count[p.label];
    std::vector<int> patch_of(count.size(), -1);
    std::size_t total = 0;
    for (std::uint32_t l = 1; l <= max_label; ++l) {
        if (count[l] < static_cast<std::size_t>(c.min_patch_points) || !supervoxels.count(l)) continue;
        patch_of[l] = static_cast<int>(r.patches.size());
        Patch p;
        p.begin = p.end = total;
        total += count[l];
        r.patches.push_back(p);
    }
    r.points.resize(total);
    if (c.keep_pixels) r.pixels.resize(total);
    for (std::size_t k = 0; k < labeled->size() && k < m.roi.size(); ++k) {
        const int pi = patch_of[(*labeled)[k].label];
        if (pi < 0) continue;
        Patch& p = r.patches[static_cast<std::size_t>(pi)];
        r.points[p.end] = m.pts[m.roi[k]];
        if (c.keep_pixels) r.pixels[p.end] = m.pix[m.roi[k]];
        ++p.end;
    }
    std::vector<Eigen::Vector3f> normals;
    for (std::uint32_t l = 1; l <= max_label; ++l) {
        if (patch_of[l] < 0) continue;
        Patch& p = r.patches[static_cast<std::size_t>(patch_of[l])];
        normals.clear();
        for (const auto& n : supervoxels.at(l)->normals_->points) {
            const Eigen::Vector3f v(n.normal_x, n.normal_y, n.normal_z);
            if (v.allFinite() && v.squaredNorm() > 0.5f) normals.push_back(v);
        }
        const std::span<const Eigen::Vector3f> pts(r.points.data() + p.begin, p.size());
        p.features = ComputePatchFeatures(pts, normals);
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        for (const auto& q : pts) sum += q;
        p.centroid = sum / static_cast<float>(p.size());
    }
    r.times.patch_features_ms = MsSince(t0);
}

namespace {

// Single linkage of patches (indices into r.patches) on their centroids at `tol`; the groups are
// appended to `out`.
void Linkage(const FallResult& r, const std::vector<int>& members, double tol, std::vector<std::vector<int>>& out) {
    const std::size_t n = members.size();
    UnionFind sets(n);
    const float tol2 = static_cast<float>(tol * tol);
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b)
            if ((r.patches[members[a]].centroid - r.patches[members[b]].centroid).squaredNorm() < tol2)
                sets.Unite(static_cast<int>(a), static_cast<int>(b));
    std::vector<int> group_of(n, -1);
    const std::size_t first = out.size();
    for (std::size_t a = 0; a < n; ++a) {
        const int root = sets.Find(static_cast<int>(a));
        if (group_of[root] < 0) group_of[root] = static_cast<int>(out.size() - first), out.emplace_back();
        out[first + group_of[root]].push_back(members[a]);
    }
}


// Linkage at `tol`; a group whose box is longer than max_cluster_length_m (a person and the
// clutter next to them) is linked again at half the tolerance, down to min_split_tolerance_m.
void SplitLinkage(const FallResult& r, const std::vector<int>& members, double tol, const FallDetectorConfig& c,
                  std::vector<std::vector<int>>& out) {
    std::vector<std::vector<int>> groups;
    Linkage(r, members, tol, groups);
    const double half = tol / 2;
    const bool may_split = c.max_cluster_length_m > 0 && half >= c.min_split_tolerance_m;
    std::vector<Eigen::Vector3f> pts;
    for (auto& g : groups) {
        if (may_split && g.size() > 1) {
            pts.clear();
            for (int pi : g) pts.insert(pts.end(), r.points.begin() + r.patches[pi].begin, r.points.begin() + r.patches[pi].end);
            if (FloorAlignedObb(pts).size.x() > c.max_cluster_length_m) {  // x: the long horizontal side
                SplitLinkage(r, g, half, c, out);
                continue;
            }
        }
        out.push_back(std::move(g));
    }
}

}  // namespace

std::vector<std::vector<int>> GroupPatches(const FallResult& r, const std::vector<int>& members,
                                           const FallDetectorConfig& c) {
    for (int m : members)
        PERCEPT_ENSURE(m >= 0 && static_cast<std::size_t>(m) < r.patches.size(), "patch {} of {}", m, r.patches.size());
    std::vector<std::vector<int>> out;
    SplitLinkage(r, members, c.cluster_tolerance_m, c, out);
    return out;
}

Eigen::Vector3d CandidatePosition(const FallResult& r, const std::vector<int>& patches, const Obb& box,
                                  const FallDetectorConfig& c) {
    if (c.weighted_position) {
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        double weight = 0;
        for (int pi : patches) {
            PERCEPT_ENSURE(pi >= 0 && static_cast<std::size_t>(pi) < r.patches.size(), "patch {} of {}", pi, r.patches.size());
            const Patch& p = r.patches[static_cast<std::size_t>(pi)];
            const double s = std::isfinite(p.score) ? std::max(0.0, double(p.score)) : 0.0;
            sum += s * s * p.centroid.head<2>().cast<double>();
            weight += s * s;
        }
        if (weight > 0 && sum.allFinite()) return {sum.x() / weight, sum.y() / weight, 0.0};
    }
    return {box.center.x(), box.center.y(), 0.0};
}

void FallDetector::Classify(FallResult& r) const {
    const FallDetectorConfig& c = config_;
    r.candidates.clear();
    r.dropped_dense_negative = 0;
    r.dropped_positions.clear();
    auto t0 = Clock::now();
    std::vector<int> positive;
    std::vector<float> rows, scores(r.patches.size(), -std::numeric_limits<float>::infinity());
    if (patch_model_) {
        rows.reserve(r.patches.size() * kPatchFeatureCount);
        for (const Patch& p : r.patches) rows.insert(rows.end(), p.features.begin(), p.features.end());
        patch_model_->ScoreBatch(rows, scores);
    }
    for (std::size_t i = 0; i < r.patches.size(); ++i) {
        Patch& p = r.patches[i];
        p.score = scores[i];
        p.positive = p.score > 0;
        if (p.positive) positive.push_back(static_cast<int>(i));
    }
    r.times.classify_patches_ms = MsSince(t0);

    // Euclidean clustering of the positive patches (single linkage on their centroids).
    t0 = Clock::now();
    std::vector<std::vector<int>> groups = GroupPatches(r, positive, c);
    std::vector<Eigen::Vector3f> pts;
    std::vector<float> patch_scores;
    for (auto& g : groups) {
        pts.clear(), patch_scores.clear();
        for (int pi : g) {
            const Patch& p = r.patches[pi];
            pts.insert(pts.end(), r.points.begin() + p.begin, r.points.begin() + p.end);
            patch_scores.push_back(p.score);
        }
        FallCandidate cand;
        cand.obb = FloorAlignedObb(pts);
        for (const Patch& p : r.patches)
            if (!p.positive && cand.obb.ContainsXy(p.centroid.head<2>().cast<double>(), c.negative_margin_m))
                ++cand.negatives_inside;
        const double fraction = double(g.size()) / double(g.size() + cand.negatives_inside);
        if (fraction < c.min_positive_fraction) {
            ++r.dropped_dense_negative;
            r.dropped_positions.emplace_back(cand.obb.center.x(), cand.obb.center.y(), 0.0);
            continue;
        }
        cand.features = ComputeClusterFeatures(cand.obb, static_cast<int>(g.size()), fraction, patch_scores);
        cand.position = CandidatePosition(r, g, cand.obb, c);
        cand.patches = std::move(g);
        r.candidates.push_back(std::move(cand));
    }
    r.times.cluster_features_ms = MsSince(t0);
    t0 = Clock::now();
    for (FallCandidate& cand : r.candidates) {
        cand.score = cluster_model_ ? cluster_model_->Score(cand.features) : std::numeric_limits<float>::quiet_NaN();
        cand.accepted = !cluster_model_ || cand.score > c.min_confidence;
    }
    r.times.classify_clusters_ms = MsSince(t0);
}

}  // namespace percept::fall
