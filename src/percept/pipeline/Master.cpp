#include "percept/pipeline/Master.hpp"

#include "percept/core/Log.hpp"
#include "percept/pose/Triangulation.hpp"
#include "percept/track/Hungarian.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace percept::pipeline {
namespace {

constexpr double kLogPeriodS = 10.0;

Eigen::Matrix3d Skew(const Eigen::Vector3d& t) {
    Eigen::Matrix3d m;
    m << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
    return m;
}

// Mean symmetric epipolar distance (pixels) over the joints two 2D skeletons share; infinity
// with fewer than 3 shared joints.
double EpipolarCost(const pose::CalibratedView& v1, const Skeleton2D& a, const pose::CalibratedView& v2,
                    const Skeleton2D& b) {
    const Isometry3d T21 = v2.T_world_cam.inverse() * v1.T_world_cam;
    const Eigen::Matrix3d E = Skew(T21.translation()) * T21.linear();
    double sum = 0;
    int n = 0;
    for (int j = 0; j < kNumCocoJoints; ++j) {
        if (!a.joints[j].valid || !b.joints[j].valid) continue;
        const Eigen::Vector2d n1 = v1.intrinsics.Normalize(a.joints[j].pixel);
        const Eigen::Vector2d n2 = v2.intrinsics.Normalize(b.joints[j].pixel);
        const Eigen::Vector3d x1(n1.x(), n1.y(), 1), x2(n2.x(), n2.y(), 1);
        const Eigen::Vector3d l2 = E * x1, l1 = E.transpose() * x2;
        const double r = x2.dot(l2);
        const double d2 = std::abs(r) / std::max(1e-12, l2.head<2>().norm()) * v2.intrinsics.fx();
        const double d1 = std::abs(r) / std::max(1e-12, l1.head<2>().norm()) * v1.intrinsics.fx();
        sum += 0.5 * (d1 + d2);
        ++n;
    }
    return n >= 3 ? sum / n : std::numeric_limits<double>::infinity();
}

}  // namespace

Master::Master(const NetworkInfo& network, const PipelineConfig& config, Callback on_processed)
    : network_(network), config_(config), on_processed_(std::move(on_processed)),
      reorder_(config.reorder_window_s), tracker_(config.tracker), people_(config.people_tracker) {}

void Master::Push(NodeOutput out) {
    ++stats_.received;
    const CameraInfo* cam = network_.Find(out.camera_id);
    if (!cam) {
        ++stats_.unknown_camera;
        log::WarnLimited("master-unknown-camera", kLogPeriodS,
                         "master: output from camera '{}', which is not in the network: dropped", out.camera_id);
        return;
    }
    // A stamp far ahead of the rest of the network would make every other camera late: drop it
    // while other cameras are live (a camera alone may move to a new clock).
    bool others_live = false;
    for (const auto& [id, st] : cameras_)
        if (id != out.camera_id && st.seen && !st.stopped) others_live = true;
    if (others_live && out.stamp_ns > newest_ns_ + static_cast<Stamp>(config_.max_stamp_jump_s * 1e9)) {
        ++stats_.stamp_jumps;
        log::WarnLimited("master-stamp-jump", kLogPeriodS,
                         "master: camera '{}' stamp is {:.1f} s ahead of the network: dropped", out.camera_id,
                         ToSeconds(out.stamp_ns - newest_ns_));
        return;
    }
    const std::size_t late0 = reorder_.late(), dup0 = reorder_.duplicates();
    reorder_.Push(std::move(out));
    if (reorder_.late() != late0) {
        ++stats_.late;
        log::WarnLimited("master-late", kLogPeriodS, "master: an output arrived after newer ones were processed, "
                                                     "or a camera's stamp went backwards: dropped");
    }
    if (reorder_.duplicates() != dup0) {
        ++stats_.duplicates;
        log::WarnLimited("master-duplicate", kLogPeriodS, "master: the same camera and stamp arrived twice: dropped");
    }
    for (auto& ready : reorder_.PopReady()) Process(std::move(ready));
}

void Master::Finish() {
    for (auto& ready : reorder_.Flush()) Process(std::move(ready));
}

void Master::CheckStopped(Stamp now) {
    for (auto& [id, st] : cameras_) {
        if (st.seen && !st.stopped && ToSeconds(now - st.last_ns) > config_.camera_timeout_s) {
            st.stopped = true;
            ++stats_.camera_stops;
            log::WarnLimited("master-camera-stopped", kLogPeriodS, "master: camera '{}' silent for {:.1f} s",
                             id, ToSeconds(now - st.last_ns));
        }
    }
}

void Master::Process(NodeOutput out) {
    CameraState& st = cameras_[out.camera_id];
    if (st.seen) {
        const double gap = ToSeconds(out.stamp_ns - st.last_ns);
        if (gap > config_.max_stamp_jump_s) {
            ++stats_.stamp_jumps;
            log::WarnLimited("master-camera-jump", kLogPeriodS, "master: camera '{}' stamps jumped {:.1f} s",
                             out.camera_id, gap);
        }
        if (st.stopped || gap > config_.camera_timeout_s) {
            if (!st.stopped) ++stats_.camera_stops;
            ++stats_.camera_restarts;
            log::WarnLimited("master-camera-restart", kLogPeriodS, "master: camera '{}' is back after {:.1f} s",
                             out.camera_id, gap);
            st.stopped = false;
        }
    }
    st.seen = true;
    st.last_ns = out.stamp_ns;
    newest_ns_ = std::max(newest_ns_, out.stamp_ns);
    CheckStopped(out.stamp_ns);

    if (out.skeletons.empty() && out.skeletons_2d.empty()) ++stats_.empty_outputs;
    for (auto& s : out.skeletons) {
        int valid = 0;
        for (auto& j : s.joints) {
            if (j.valid && !(j.position.allFinite() && j.covariance.allFinite())) {
                j.valid = false;
                ++stats_.nan_joints;
                log::WarnLimited("master-nan-joint", kLogPeriodS, "master: camera '{}' sent non-finite joints: ignored",
                                 out.camera_id);
            }
            valid += j.valid;
        }
        if (valid == 0) ++stats_.empty_skeletons;
    }
    for (auto& s : out.skeletons_2d)
        for (auto& j : s.joints)
            if (j.valid && !j.pixel.allFinite()) {
                j.valid = false;
                ++stats_.nan_joints;
            }
    const CameraInfo* camera = network_.Find(out.camera_id);  // known: Push dropped the others
    if (camera && camera->has_depth && config_.people_detection) {
        std::vector<track::WorldDetection> people;
        people.reserve(out.detections.size());
        for (const auto& d : out.detections) {
            track::WorldDetection w;
            const Eigen::Vector3d top = out.T_world_cam * d.top_cam;
            w.position = top.head<2>();
            w.height_m = d.height_m;
            w.range_m = d.top_cam.norm();
            w.confidence = d.confidence;
            people.push_back(w);
        }
        stats_.people_detections += people.size();
        people_.Process(out.stamp_ns, people);  // also when empty: time moves on
    }
    if (!out.skeletons_2d.empty() || (camera && !camera->has_depth)) {
        Triangulate(out);
        ++stats_.processed;
        if (on_processed_) on_processed_(out, tracker_);
        return;
    }
    tracker_.Process(out);
    ++stats_.processed;
    if (on_processed_) on_processed_(out, tracker_);
}

// Cameras without depth: group this output's 2D skeletons with those of the other depth-less
// cameras taken within rgb_sync_window_s (by epipolar consistency, Hungarian per view pair),
// triangulate each group seen in two or more views, and give the results to the tracker.
void Master::Triangulate(const NodeOutput& out) {
    latest_2d_[out.camera_id] = out;
    std::vector<pose::CalibratedView> views;
    std::vector<const NodeOutput*> outs;
    for (const auto& [id, o] : latest_2d_) {
        if (std::abs(ToSeconds(o.stamp_ns - out.stamp_ns)) > config_.rgb_sync_window_s) continue;
        const CameraInfo* cam = network_.Find(id);
        if (!cam || !(cam->color || cam->depth)) continue;
        views.push_back({cam->color ? *cam->color : *cam->depth, o.T_world_cam});
        outs.push_back(&o);
    }
    NodeOutput world;
    world.camera_id = "triangulated";
    world.stamp_ns = out.stamp_ns;
    world.frame_index = out.frame_index;
    std::size_t self = 0;
    for (std::size_t v = 0; v < outs.size(); ++v)
        if (outs[v]->camera_id == out.camera_id) self = v;
    if (views.size() >= 2) {
        const auto& anchors = outs[self]->skeletons_2d;
        // group[a][v] = index of the skeleton in view v that goes with anchor a (-1: none)
        std::vector<std::vector<int>> group(anchors.size(), std::vector<int>(views.size(), -1));
        for (std::size_t a = 0; a < anchors.size(); ++a) group[a][self] = static_cast<int>(a);
        const double gate = config_.triangulation.max_error_px;
        for (std::size_t v = 0; v < views.size(); ++v) {
            if (v == self) continue;
            const auto& others = outs[v]->skeletons_2d;
            if (anchors.empty() || others.empty()) continue;
            Eigen::MatrixXd cost(static_cast<Eigen::Index>(anchors.size()), static_cast<Eigen::Index>(others.size()));
            for (std::size_t a = 0; a < anchors.size(); ++a)
                for (std::size_t b = 0; b < others.size(); ++b)
                    cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
                        EpipolarCost(views[self], anchors[a], views[v], others[b]);
            for (const auto& [a, b] : track::AssignWithGate(cost, gate)) group[a][v] = static_cast<int>(b);
        }
        for (std::size_t a = 0; a < anchors.size(); ++a) {
            std::vector<pose::CalibratedView> vs;
            std::vector<Skeleton2D> sk;
            for (std::size_t v = 0; v < views.size(); ++v)
                if (group[a][v] >= 0) {
                    vs.push_back(views[v]);
                    sk.push_back(outs[v]->skeletons_2d[static_cast<std::size_t>(group[a][v])]);
                }
            if (vs.size() < 2) continue;
            Skeleton3D s = pose::TriangulateSkeleton(vs, sk, config_.triangulation);
            if (s.CountValid() < config_.min_joints) continue;
            world.skeletons.push_back(std::move(s));
            ++stats_.triangulated;
        }
    }
    tracker_.Process(world);  // also when empty: time moves on for the tracker
}

}  // namespace percept::pipeline
