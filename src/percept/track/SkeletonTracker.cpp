#include "percept/track/SkeletonTracker.hpp"

#include "percept/track/Hungarian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace percept::track {

namespace {

// The joints a skeleton's centroid is made of (Centroid() below): the chest, else the valid
// shoulders and hips, else every valid joint.
std::vector<int> CentroidJoints(const Skeleton3D& s) {
    auto ok = [&](Joint j) { return s[j].valid && s[j].position.allFinite(); };
    if (ok(Joint::kChest)) return {Index(Joint::kChest)};
    std::vector<int> out;
    for (Joint j : {Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftHip, Joint::kRightHip}) {
        if (ok(j)) out.push_back(Index(j));
    }
    if (out.empty()) {
        for (int j = 0; j < kNumJoints; ++j) {
            if (ok(static_cast<Joint>(j))) out.push_back(j);
        }
    }
    return out;
}

}  // namespace

std::optional<Eigen::Vector3d> Centroid(const Skeleton3D& s) {
    if (s[Joint::kChest].valid && s[Joint::kChest].position.allFinite()) return s[Joint::kChest].position;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (Joint j : {Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftHip, Joint::kRightHip}) {
        if (s[j].valid && s[j].position.allFinite()) {
            sum += s[j].position;
            ++n;
        }
    }
    if (n == 0) {
        for (const Joint3D& j : s.joints) {
            if (j.valid && j.position.allFinite()) {
                sum += j.position;
                ++n;
            }
        }
    }
    if (n == 0) return std::nullopt;
    return Eigen::Vector3d(sum / n);
}

SkeletonTracker::SkeletonTracker(const SkeletonTrackerConfig& config) : config_(config) {}

Eigen::Matrix3d SkeletonTracker::JointCovariance(const Joint3D& j) const {
    const Eigen::Matrix3d& c = j.covariance;
    const bool usable = c.allFinite() && c.diagonal().minCoeff() > 1e-8;
    const double s = config_.default_joint_sigma_m;
    return usable ? c : Eigen::Matrix3d(s * s * Eigen::Matrix3d::Identity());
}

void SkeletonTracker::Start(const Skeleton3D& s, const Eigen::Vector3d& centroid, Stamp t) {
    const double cs = config_.default_joint_sigma_m;
    TrackState track{next_id_++, KalmanFilter(centroid, cs * cs * Eigen::Matrix3d::Identity(), config_.centroid_motion),
                     {}, t, t, t, 1, config_.confirm_hits <= 1};
    for (int j = 0; j < kNumJoints; ++j) {
        if (!s.joints[j].valid) continue;
        track.joints[j].filter.emplace(s.joints[j].position, JointCovariance(s.joints[j]), config_.joint_filter);
        track.joints[j].last_ns = t;
    }
    tracks_.push_back(std::move(track));
    ++stats_.tracks_created;
}

void SkeletonTracker::UpdateTrack(TrackState& track, const Skeleton3D& s, const Eigen::Vector3d& centroid, Stamp t) {
    const double cs = config_.default_joint_sigma_m;
    track.centroid.Update(centroid, cs * cs * Eigen::Matrix3d::Identity());
    for (int j = 0; j < kNumJoints; ++j) {
        JointState& js = track.joints[j];
        if (!s.joints[j].valid) continue;  // missing joints keep their prediction
        const Eigen::Matrix3d R = JointCovariance(s.joints[j]);
        if (!js.filter) {
            js.filter.emplace(s.joints[j].position, R, config_.joint_filter);
        } else {
            js.filter->Predict(ToSeconds(t - js.last_ns));
            js.filter->Update(s.joints[j].position, R);
        }
        js.last_ns = t;
    }
    track.last_ns = t;
    track.filter_ns = t;
    ++track.hits;
    if (track.hits >= config_.confirm_hits) track.confirmed = true;
}

void SkeletonTracker::Process(const NodeOutput& out) {
    ++stats_.inputs;
    const Stamp t = out.stamp_ns;
    if (any_ && t < newest_ns_) {
        ++stats_.late_inputs;
        return;
    }
    any_ = true;
    newest_ns_ = t;

    // Skeletons to the world frame, with their centroids; unusable joints dropped.
    std::vector<Skeleton3D> skeletons;
    std::vector<Eigen::Vector3d> centroids;
    std::vector<std::vector<int>> subsets;
    for (const Skeleton3D& cam : out.skeletons) {
        ++stats_.skeletons;
        Skeleton3D w = cam.Transformed(out.T_world_cam);
        for (Joint3D& j : w.joints) {
            if (j.valid && !j.position.allFinite()) {
                j.valid = false;
                ++stats_.invalid_joints;
            }
        }
        const auto c = Centroid(w);
        if (!c) {
            ++stats_.empty_skeletons;
            continue;
        }
        subsets.push_back(CentroidJoints(w));
        skeletons.push_back(std::move(w));
        centroids.push_back(*c);
    }

    // Predict every track's centroid to this instant.
    for (TrackState& track : tracks_) {
        track.centroid.Predict(ToSeconds(t - track.filter_ns));
        track.filter_ns = t;
    }
    // Costs: squared Mahalanobis distance between a skeleton and each track over the joints both
    // have (the mean of those joints in the skeleton against the same mean of the track's joint
    // filters predicted to now: a camera that sees only the legs compares legs with legs),
    // under the track's centroid covariance. The track's chest estimate is that mean moved by
    // the track's own chest-to-mean offset.
    const double cs = config_.default_joint_sigma_m;
    const Eigen::Matrix3d R = cs * cs * Eigen::Matrix3d::Identity();
    const double inf = std::numeric_limits<double>::infinity();
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(skeletons.size()), static_cast<Eigen::Index>(tracks_.size()));
    std::vector<std::vector<Eigen::Vector3d>> chest_estimate(skeletons.size(), std::vector<Eigen::Vector3d>(tracks_.size()));
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
        const TrackState& tr = tracks_[k];
        const Eigen::Vector3d chest = tr.centroid.position();
        const Eigen::Matrix3d S_inv = (tr.centroid.covariance().topLeftCorner<3, 3>() + R).inverse();
        std::array<Eigen::Vector3d, kNumJoints> predicted;
        for (int j = 0; j < kNumJoints; ++j) {
            const JointState& js = tr.joints[j];
            if (js.filter) predicted[j] = js.filter->position() + js.filter->velocity() * ToSeconds(t - js.last_ns);
        }
        for (std::size_t i = 0; i < skeletons.size(); ++i) {
            Eigen::Vector3d det = Eigen::Vector3d::Zero(), trk = Eigen::Vector3d::Zero();
            int n = 0;
            for (int j = 0; j < kNumJoints; ++j) {
                if (!skeletons[i].joints[j].valid || !tr.joints[j].filter) continue;
                det += skeletons[i].joints[j].position;
                trk += predicted[j];
                ++n;
            }
            const auto row = static_cast<Eigen::Index>(i), col = static_cast<Eigen::Index>(k);
            if (n == 0) {  // nothing in common: cannot be compared
                cost(row, col) = inf;
                continue;
            }
            det /= n;
            trk /= n;
            const Eigen::Vector3d r = det - trk;
            cost(row, col) = r.dot(S_inv * r);
            chest_estimate[i][k] = det + (chest - trk);
        }
    }
    std::vector<bool> matched(skeletons.size(), false);
    for (const auto& [i, k] : AssignWithGate(cost, config_.gate_chi2)) {
        UpdateTrack(tracks_[k], skeletons[i], chest_estimate[i][k], t);
        matched[i] = true;
    }
    // Remove tracks unseen for too long (before starting new ones from this input).
    const auto old = std::remove_if(tracks_.begin(), tracks_.end(), [&](const TrackState& tr) {
        const double unseen = ToSeconds(t - tr.last_ns);
        return unseen > (tr.confirmed ? config_.timeout_s : config_.tentative_timeout_s);
    });
    stats_.tracks_removed += static_cast<std::size_t>(tracks_.end() - old);
    tracks_.erase(old, tracks_.end());
    for (std::size_t i = 0; i < skeletons.size(); ++i) {
        if (!matched[i]) Start(skeletons[i], centroids[i], t);
    }
}

std::vector<Track> SkeletonTracker::Tracks() const {
    std::vector<Track> out;
    for (const TrackState& tr : tracks_) {
        if (!tr.confirmed) continue;
        Track t;
        t.id = tr.id;
        t.first_seen_ns = tr.first_ns;
        t.last_seen_ns = tr.last_ns;
        t.velocity = tr.centroid.velocity();
        Skeleton3D s;
        for (int j = 0; j < kNumJoints; ++j) {
            const JointState& js = tr.joints[j];
            if (!js.filter) continue;
            UnscentedKalmanFilter f = *js.filter;
            f.Predict(ToSeconds(newest_ns_ - js.last_ns));  // every joint at the same instant
            s.joints[j].position = f.position();
            s.joints[j].covariance = f.covariance().topLeftCorner<3, 3>();
            s.joints[j].valid = true;
            s.joints[j].confidence = 1.0f;
        }
        const Eigen::Vector3d c = tr.centroid.position();
        t.position = Eigen::Vector3d(c.x(), c.y(), 0.0);
        t.skeleton = s;
        t.confidence = std::min(1.0f, static_cast<float>(tr.hits) / (3.0f * config_.confirm_hits));
        out.push_back(std::move(t));
    }
    return out;
}

void ReorderBuffer::Push(NodeOutput out) {
    const auto last = last_by_camera_.find(out.camera_id);
    if (last != last_by_camera_.end() && out.stamp_ns == last->second) {
        ++duplicates_;  // the same frame again
        return;
    }
    if ((any_released_ && out.stamp_ns < released_) ||
        (last != last_by_camera_.end() && out.stamp_ns < last->second)) {
        ++late_;  // too old to be placed in order, or this camera went backwards
        return;
    }
    last_by_camera_[out.camera_id] = out.stamp_ns;
    newest_ = std::max(newest_, out.stamp_ns);
    held_.emplace(out.stamp_ns, std::move(out));
}

std::vector<NodeOutput> ReorderBuffer::PopReady() {
    std::vector<NodeOutput> ready;
    while (!held_.empty() && held_.begin()->first <= newest_ - window_ns_) {
        released_ = held_.begin()->first;
        any_released_ = true;
        ready.push_back(std::move(held_.begin()->second));
        held_.erase(held_.begin());
    }
    return ready;
}

std::vector<NodeOutput> ReorderBuffer::Flush() {
    std::vector<NodeOutput> all;
    for (auto& [stamp, out] : held_) {  // NOLINT(performance-for-range-copy)
        released_ = stamp;
        any_released_ = true;
        all.push_back(std::move(out));
    }
    held_.clear();
    return all;
}

}  // namespace percept::track
