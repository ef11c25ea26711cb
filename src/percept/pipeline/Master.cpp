#include "percept/pipeline/Master.hpp"

#include "percept/nn/ModelPath.hpp"
#include "percept/pipeline/CameraNode.hpp"

#include "percept/core/Log.hpp"
#include "percept/core/Statistics.hpp"
#include "percept/pose/Triangulation.hpp"
#include "percept/track/Hungarian.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace percept::pipeline {
namespace {

constexpr double kLogPeriodS = 10.0;

// The distance (m) between the viewing rays of one joint in two views, or infinity when their
// closest points lie behind either camera (parallel rays: the distance of the second centre to
// the first ray).
double RayDistance(const Eigen::Vector3d& c1, const Eigen::Vector3d& d1, const Eigen::Vector3d& c2,
                   const Eigen::Vector3d& d2) {
    const Eigen::Vector3d w = c1 - c2;
    const double b = d1.dot(d2), d = d1.dot(w), e = d2.dot(w);
    const double den = 1.0 - b * b;  // unit directions
    if (den < 1e-9) return (w - d1 * d1.dot(w)).norm();
    const double s = (b * e - d) / den, t = (e - b * d) / den;
    if (s <= 0 || t <= 0) return std::numeric_limits<double>::infinity();
    return (w + s * d1 - t * d2).norm();
}

// A skeleton's joints as world rays (unit directions; a zero direction for a missing joint).
struct Rays {
    Eigen::Vector3d centre;
    std::array<Eigen::Vector3d, kNumCocoJoints> dir;
};

Rays MakeRays(const pose::CalibratedView& v, const Skeleton2D& s) {
    Rays r;
    r.centre = v.T_world_cam.translation();
    for (int j = 0; j < kNumCocoJoints; ++j) {
        r.dir[j].setZero();
        if (!s.joints[j].valid) continue;
        const Eigen::Vector2d n = v.intrinsics.Normalize(s.joints[j].pixel);
        r.dir[j] = (v.T_world_cam.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
    }
    return r;
}

// The median over shared joints of the distance between their rays (metres); infinity with
// fewer than 3 shared joints. Metric, so the same gate holds for any image size, focal length
// and distance to the camera; the median keeps one mismatched joint from deciding.
double RayCost(const Rays& a, const Rays& b) {
    std::vector<double> d;
    d.reserve(kNumCocoJoints);
    for (int j = 0; j < kNumCocoJoints; ++j)
        if (!a.dir[j].isZero() && !b.dir[j].isZero()) d.push_back(RayDistance(a.centre, a.dir[j], b.centre, b.dir[j]));
    if (d.size() < 3) return std::numeric_limits<double>::infinity();
    return UpperMedianInPlace(d.begin(), d.end());
}

}  // namespace

Master::Master(const NetworkInfo& network, const PipelineConfig& config, Callback on_processed)
    : network_(network), config_(config), on_processed_(std::move(on_processed)),
      reorder_(config.reorder_window_s), tracker_(config.tracker), people_(config.people_tracker) {
    if (config.faces.enabled) faces_.emplace(config.faces);
    if (config.depth_fuse && config.skeleton_source != "rgb")
        fuser_ = std::make_shared<const fusion::DepthSkeletonEstimator>(
            SharedBodyPartForest(nn::FindModelFile(config.body_part_forest)), config.depth_skeleton);
}

std::vector<Track> Master::Tracks(const track::TrackOutputOptions& options) const {
    std::vector<Track> tracks = tracker_.Tracks(options);
    if (faces_) faces_->Label(tracks);
    return tracks;
}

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
    FlushInstant();
    FlushDepthInstant();
}

void Master::SaveFaceGallery() {
    if (faces_) faces_->SaveGallery();
}

// The tracker on one input; an input it cannot take (e.g. a configured covariance that
// overflows) is counted and logged, and the run goes on.
void Master::FeedTracker(const NodeOutput& out, const std::vector<std::vector<track::BearingView>>* views,
                         const std::vector<NodeOutput>* views_outputs) {
    try {
        tracker_.Process(out, views);
        if (!faces_) return;
        // The faces go to the tracks just updated: those of `out`, or, for a triangulated
        // instant, of its views (rays, in their cameras' frames).
        bool any = !out.faces.empty();
        if (views_outputs)
            for (const NodeOutput& o : *views_outputs) any = any || !o.faces.empty();
        if (!any && !faces_->active()) return;
        const std::vector<Track> tracks = tracker_.Tracks();
        faces_->Update(out, tracks);
        if (views_outputs)
            for (const NodeOutput& o : *views_outputs)
                if (!o.faces.empty()) faces_->Update(o, tracks);
    } catch (const Error& e) {
        ++stats_.tracker_errors;
        log::WarnLimited("master-tracker-error", kLogPeriodS, "master: the tracker rejected an input of camera '{}': {}",
                         out.camera_id, e.what());
    }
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

    if (out.skeletons.empty() && out.skeletons_2d.empty() && out.person_clouds.empty()) ++stats_.empty_outputs;
    for (auto& s : out.skeletons) {
        if (const int dropped = s.DropNonFiniteJoints(true); dropped > 0) {
            stats_.nan_joints += static_cast<std::size_t>(dropped);
            log::WarnLimited("master-nan-joint", kLogPeriodS, "master: camera '{}' sent non-finite joints: ignored",
                             out.camera_id);
        }
        if (s.CountValid() == 0) ++stats_.empty_skeletons;
    }
    for (auto& s : out.skeletons_2d) stats_.nan_joints += static_cast<std::size_t>(s.DropNonFiniteJoints());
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
        ++stats_.processed;
        AddToInstant(std::move(out));  // its callback comes once its instant is triangulated
        return;
    }
    if (fuser_) {  // skeleton.fuse: its callback comes once its instant's people are fused
        ++stats_.processed;
        AddToDepthInstant(std::move(out));
        return;
    }
    FlushInstant();  // the tracker takes inputs in stamp order
    FeedTracker(out);
    ++stats_.processed;
    if (on_processed_) on_processed_(out, tracker_);
}

// Cameras without depth: the 2D outputs of one instant (within rgb_sync_window_s of its first
// output, one per camera) are held until every live camera without depth has sent its own, or
// a later instant (or an output with depth) comes; then the instant is triangulated once.
bool Master::EndsInstant(const std::vector<NodeOutput>& instant, const NodeOutput& out) const {
    if (instant.empty()) return false;
    bool again = false;
    for (const auto& o : instant) again = again || o.camera_id == out.camera_id;
    return again || ToSeconds(out.stamp_ns - instant.front().stamp_ns) > config_.rgb_sync_window_s;
}

bool Master::InstantComplete(const std::vector<NodeOutput>& instant, bool depth) const {
    for (const auto& cam : network_.cameras) {
        if (cam.has_depth != depth) continue;
        const auto st = cameras_.find(cam.id);
        if (st != cameras_.end() && st->second.stopped) continue;
        bool in = false;
        for (const auto& o : instant) in = in || o.camera_id == cam.id;
        if (!in) return false;  // still waiting for this camera
    }
    return true;
}

void Master::AddToInstant(NodeOutput out) {
    FlushDepthInstant();  // the tracker takes inputs in stamp order
    if (EndsInstant(instant_, out)) FlushInstant();
    instant_.push_back(std::move(out));
    if (InstantComplete(instant_, false)) FlushInstant();
}

// Groups the instant's 2D skeletons across views (each skeleton of each view in at most one
// group; a skeleton joins the group whose members' rays it meets best, by the Hungarian
// algorithm under the metric gate), triangulates each group seen in two or more views, and
// gives the results to the tracker at the instant's newest stamp.
void Master::FlushInstant() {
    if (instant_.empty()) return;
    std::vector<pose::CalibratedView> views;
    std::vector<const NodeOutput*> outs;
    for (const auto& o : instant_) {
        const CameraInfo* cam = network_.Find(o.camera_id);
        if (!cam || !(cam->color || cam->depth)) continue;
        views.push_back({cam->color ? *cam->color : *cam->depth, o.T_world_cam});
        outs.push_back(&o);
    }
    NodeOutput world;
    world.camera_id = "triangulated";
    world.stamp_ns = instant_.back().stamp_ns;
    world.frame_index = instant_.back().frame_index;
    // groups[g][v] = index of the skeleton in view v (-1: none); rays[g] its members' rays.
    std::vector<std::vector<int>> groups;
    std::vector<std::vector<Rays>> rays;
    const double gate = config_.rgb_association_gate_m;
    for (std::size_t v = 0; v < views.size(); ++v) {
        const auto& sk = outs[v]->skeletons_2d;
        std::vector<Rays> mine;
        mine.reserve(sk.size());
        for (const auto& s : sk) mine.push_back(MakeRays(views[v], s));
        std::vector<int> group_of(sk.size(), -1);
        if (!groups.empty() && !sk.empty()) {
            Eigen::MatrixXd cost(static_cast<Eigen::Index>(groups.size()), static_cast<Eigen::Index>(sk.size()));
            for (std::size_t g = 0; g < groups.size(); ++g)
                for (std::size_t b = 0; b < sk.size(); ++b) {
                    double sum = 0;
                    for (const Rays& r : rays[g]) sum += RayCost(r, mine[b]);
                    cost(static_cast<Eigen::Index>(g), static_cast<Eigen::Index>(b)) = sum / double(rays[g].size());
                }
            for (const auto& [g, b] : track::AssignWithGate(cost, gate)) group_of[b] = static_cast<int>(g);
        }
        for (std::size_t b = 0; b < sk.size(); ++b) {
            if (group_of[b] < 0) {
                group_of[b] = static_cast<int>(groups.size());
                groups.emplace_back(views.size(), -1);
                rays.emplace_back();
            }
            groups[static_cast<std::size_t>(group_of[b])][v] = static_cast<int>(b);
            rays[static_cast<std::size_t>(group_of[b])].push_back(mine[b]);
        }
    }
    std::vector<std::vector<track::BearingView>> bearings;  // per triangulated skeleton, its views
    for (const auto& group : groups) {
        std::vector<pose::CalibratedView> vs;
        std::vector<Skeleton2D> sk;
        for (std::size_t v = 0; v < views.size(); ++v)
            if (group[v] >= 0) {
                vs.push_back(views[v]);
                sk.push_back(outs[v]->skeletons_2d[static_cast<std::size_t>(group[v])]);
            }
        if (vs.size() < 2) continue;
        Skeleton3D s = pose::TriangulateSkeleton(vs, sk, config_.triangulation);
        if (s.CountValid() < config_.min_joints) continue;
        world.skeletons.push_back(std::move(s));
        ++stats_.triangulated;
        auto& b = bearings.emplace_back();  // the views (bearing updates, confirmation by views)
        for (std::size_t k = 0; k < vs.size(); ++k) b.push_back({vs[k].intrinsics, vs[k].T_world_cam, sk[k]});
    }
    ++stats_.instants_triangulated;
    last_triangulated_ = world.skeletons;
    FeedTracker(world, &bearings, &instant_);  // also when empty: time moves on for the tracker
    // The instant's outputs, in arrival order, now that the tracker holds their result.
    std::vector<NodeOutput> done;
    done.swap(instant_);
    if (on_processed_)
        for (const NodeOutput& o : done) on_processed_(o, tracker_);
}

// skeleton.fuse: the depth cameras' outputs of one instant (within rgb_sync_window_s of its
// first, one per camera) are held until every live depth camera has sent its own, or a later
// instant comes; then each person's clouds from all the cameras are fused once.
void Master::AddToDepthInstant(NodeOutput out) {
    FlushInstant();
    if (EndsInstant(depth_instant_, out)) FlushDepthInstant();
    depth_instant_.push_back(std::move(out));
    if (InstantComplete(depth_instant_, true)) FlushDepthInstant();
}

// Groups the instant's person clouds by floor position (a cloud joins the nearest group within
// 0.5 m), fuses each group (fusion::DepthSkeletonEstimator::EstimateFused, the view with the most
// points as the reference; facing hints from the fused people of the previous instant), and
// gives the instant's outputs, then the fused skeletons (world frame), to the tracker.
void Master::FlushDepthInstant() {
    if (depth_instant_.empty()) return;
    ++stats_.depth_instants;
    struct Cloud {
        const CameraInfo* camera;
        NodeOutput* out;
        std::size_t k;
        Eigen::Vector2d xy;  // world floor position of the cloud's centroid
    };
    std::vector<Cloud> clouds;
    for (auto& o : depth_instant_) {
        const CameraInfo* cam = network_.Find(o.camera_id);
        if (!cam || !cam->depth) continue;
        for (std::size_t k = 0; k < o.person_clouds.size(); ++k) {
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // the mean in the camera frame, moved once
            std::size_t n = 0;
            for (const auto& p : o.person_clouds[k])
                if (p.allFinite()) sum += p.cast<double>(), ++n;
            if (n) clouds.push_back({cam, &o, k, (o.T_world_cam * (sum / static_cast<double>(n))).head<2>()});
        }
    }
    constexpr double kSamePersonM = 0.5;
    std::vector<std::vector<std::size_t>> groups;
    std::vector<Eigen::Vector2d> centre;
    for (std::size_t i = 0; i < clouds.size(); ++i) {
        std::size_t best = groups.size();
        double bd = kSamePersonM;
        for (std::size_t g = 0; g < groups.size(); ++g)
            if (const double d = (centre[g] - clouds[i].xy).norm(); d < bd) bd = d, best = g;
        if (best == groups.size()) {
            groups.emplace_back();
            centre.push_back(clouds[i].xy);
        }
        auto& members = groups[best];
        members.push_back(i);
        centre[best] = (centre[best] * static_cast<double>(members.size() - 1) + clouds[i].xy) / static_cast<double>(members.size());
    }
    NodeOutput world;
    world.camera_id = "fused-depth";
    world.stamp_ns = depth_instant_.back().stamp_ns;
    world.frame_index = depth_instant_.back().frame_index;
    const double t_s = ToSeconds(world.stamp_ns);
    std::vector<fusion::FacingMemory> now;
    for (const auto& members : groups) {
        std::vector<fusion::PersonView> views;
        std::vector<Eigen::Vector3f> points;  // world frame: where the legs are
        std::size_t reference = 0;
        for (std::size_t i : members) {
            const Cloud& c = clouds[i];
            auto& pts = c.out->person_clouds[c.k];  // fused once here: moved, not copied
            for (const auto& p : pts) points.push_back((c.out->T_world_cam * p.cast<double>()).cast<float>());
            if (!views.empty() && pts.size() > views[reference].points_cam.size()) reference = views.size();
            views.push_back({c.camera->id, c.out->T_world_cam, *c.camera->depth, std::move(pts)});
        }
        ++stats_.fused_people;
        const auto legs = fusion::MotionCentre(points, Isometry3d::Identity());
        fusion::FacingMemory memory;
        double best = 0.3;
        for (const auto& m : fused_facing_)
            if (legs && m.started && (m.xy - *legs).norm() < best) best = (m.xy - *legs).norm(), memory = m;
        const fusion::FacingHints hints = legs ? fusion::AdvanceFacing(memory, *legs, t_s) : fusion::FacingHints{};
        const auto r = fuser_->EstimateFused(views, hints, reference);
        fusion::RememberFacing(memory, r.frontal);
        if (memory.started) now.push_back(memory);
        if (!r.ok()) {
            ++stats_.fused_failed;
            continue;
        }
        ++stats_.fused_skeletons;
        stats_.fused_single_view += r.single_view;
        world.skeletons.push_back(r.skeleton);
    }
    fused_facing_ = std::move(now);
    std::vector<NodeOutput> done;
    done.swap(depth_instant_);
    for (const NodeOutput& o : done) FeedTracker(o);  // their detections went to the people tracker already
    FeedTracker(world);
    if (on_processed_)
        for (const NodeOutput& o : done) on_processed_(o, tracker_);
}

}  // namespace percept::pipeline
