#include "percept/eval/Metrics.hpp"

#include <algorithm>

#include "percept/track/Hungarian.hpp"

#include <Eigen/Core>

#include <limits>

namespace percept::eval {
namespace {

std::optional<Eigen::Vector3d> Chest(const Skeleton3D& s) {
    if (s[Joint::kChest].valid) return s[Joint::kChest].position;
    const auto& l = s[Joint::kLeftShoulder];
    const auto& r = s[Joint::kRightShoulder];
    if (l.valid && r.valid) return Eigen::Vector3d(0.5 * (l.position + r.position));
    return s.MeanPosition();
}

}  // namespace

std::set<std::int64_t> VisiblePeople(const CameraTruthFrame& truth, int min_joints) {
    std::set<std::int64_t> out;
    for (const auto& p : truth.people) {
        int n = 0;
        for (int j = 0; j < kNumCocoJoints; ++j) n += p.joints[j].state == JointProjection::kVisible;
        if (n >= min_joints) out.insert(p.id);
    }
    return out;
}

std::vector<int> MotAccumulator::Add(Stamp stamp_ns, const std::vector<std::int64_t>& person_ids,
                                     const std::vector<bool>& care, const std::vector<std::int64_t>& track_ids,
                                     const std::function<double(std::size_t, std::size_t)>& dist) {
    ++mot_.frames;
    const std::size_t np = person_ids.size(), nt = track_ids.size();
    const double thr = config_.match_threshold_m;
    // CLEAR MOT: keep last instant's correspondences that are still within the threshold, then
    // assign the rest by the Hungarian algorithm on distance.
    std::vector<int> match_of_gt(np, -1);
    std::vector<bool> track_used(nt, false);
    for (std::size_t i = 0; i < np; ++i) {
        const auto it = last_track_of_.find(person_ids[i]);
        if (it == last_track_of_.end()) continue;
        for (std::size_t k = 0; k < nt; ++k)
            if (track_ids[k] == it->second && !track_used[k] && dist(i, k) <= thr) {
                match_of_gt[i] = static_cast<int>(k);
                track_used[k] = true;
            }
    }
    std::vector<std::size_t> gi, tk;
    for (std::size_t i = 0; i < np; ++i)
        if (match_of_gt[i] < 0) gi.push_back(i);
    for (std::size_t k = 0; k < nt; ++k)
        if (!track_used[k]) tk.push_back(k);
    if (!gi.empty() && !tk.empty()) {
        Eigen::MatrixXd cost(static_cast<Eigen::Index>(gi.size()), static_cast<Eigen::Index>(tk.size()));
        for (std::size_t a = 0; a < gi.size(); ++a)
            for (std::size_t b = 0; b < tk.size(); ++b)
                cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = dist(gi[a], tk[b]);
        for (const auto& [a, b] : track::AssignWithGate(cost, thr)) {
            match_of_gt[gi[a]] = static_cast<int>(tk[b]);
            track_used[tk[b]] = true;
        }
    }
    for (std::size_t i = 0; i < np; ++i) {
        const int k = match_of_gt[i];
        if (k < 0) {
            if (care[i]) ++mot_.misses, ++mot_.ground_truth;
            continue;
        }
        if (!care[i]) {  // a track on a person no camera sees: neither hit nor false positive
            match_of_gt[i] = -1;
            continue;
        }
        ++mot_.ground_truth;
        ++mot_.matches;
        mot_.distance_sum += dist(i, static_cast<std::size_t>(k));
        const std::int64_t tid = track_ids[static_cast<std::size_t>(k)];
        const auto last = last_track_of_.find(person_ids[i]);
        if (last != last_track_of_.end() && last->second != tid) {
            ++mot_.id_switches;
            const auto when = last_match_ns_.find(person_ids[i]);
            if (when != last_match_ns_.end() && ToSeconds(stamp_ns - when->second) > config_.reentry_gap_s)
                ++mot_.id_switches_after_absence;
        }
        last_track_of_[person_ids[i]] = tid;
        last_match_ns_[person_ids[i]] = stamp_ns;
    }
    // Tracks matched to don't-care people are not false positives (they count as used).
    for (std::size_t k = 0; k < nt; ++k)
        if (!track_used[k]) ++mot_.false_positives;
    return match_of_gt;
}

void PoseEvaluator::Add(const std::vector<Track>& tracks, const TruthInstant& truth) {
    const auto& people = truth.world->people;
    std::vector<std::optional<Eigen::Vector3d>> gt_c(people.size()), tr_c(tracks.size());
    std::vector<std::int64_t> pid(people.size()), tid(tracks.size());
    std::vector<bool> care(people.size());
    for (std::size_t i = 0; i < people.size(); ++i) {
        gt_c[i] = Chest(people[i].skeleton);
        pid[i] = people[i].id;
        care[i] = truth.visible.count(people[i].id) > 0;
    }
    for (std::size_t k = 0; k < tracks.size(); ++k) {
        if (tracks[k].skeleton) tr_c[k] = Chest(*tracks[k].skeleton);
        tid[k] = tracks[k].id;
    }
    auto dist = [&](std::size_t i, std::size_t k) {
        return (gt_c[i] && tr_c[k]) ? (*gt_c[i] - *tr_c[k]).norm() : std::numeric_limits<double>::infinity();
    };
    const std::vector<int> match = mot_.Add(truth.world->stamp_ns, pid, care, tid, dist);
    for (std::size_t i = 0; i < people.size(); ++i) {
        if (match[i] < 0) continue;
        const Track& tr = tracks[static_cast<std::size_t>(match[i])];
        // Joint errors of the matched pair.
        const Skeleton3D& est = *tr.skeleton;
        const Skeleton3D& gt = people[i].skeleton;
        for (int j = 0; j < kNumJoints; ++j)
            if (est.joints[j].valid && gt.joints[j].valid) mpjpe_.Add(j, (est.joints[j].position - gt.joints[j].position).norm());
        if (truth.reference && truth.reference_camera) {
            const Intrinsics& K = truth.reference_camera->depth ? *truth.reference_camera->depth : *truth.reference_camera->color;
            const Isometry3d T_cam_world = truth.T_world_reference.inverse();
            for (const auto& pp : truth.reference->people) {
                if (pp.id != people[i].id) continue;
                for (int j = 0; j < kNumJoints; ++j) {
                    if (pp.joints[j].state != JointProjection::kVisible || !est.joints[j].valid) continue;
                    const Eigen::Vector3d pc = T_cam_world * est.joints[j].position;
                    if (pc.z() <= 0.05) continue;
                    reprojection_.Add(j, (K.Project(pc) - pp.joints[j].pixel).norm());
                }
            }
        }
    }
}

TruthLog::TruthLog(std::string reference_camera, int min_visible_joints, double keep_s)
    : reference_(std::move(reference_camera)), min_visible_joints_(min_visible_joints),
      keep_ns_(static_cast<Stamp>(keep_s * 1e9)) {}

void TruthLog::Add(const std::string& camera_id, const CameraTruthFrame& truth) {
    auto visible = VisiblePeople(truth, min_visible_joints_);
    std::lock_guard lock(mutex_);
    auto& log = visible_[camera_id];
    // Frames of one camera come in order; keep the log sorted should one come late.
    auto at = log.end();
    while (at != log.begin() && std::prev(at)->first > truth.stamp_ns) --at;
    log.emplace(at, truth.stamp_ns, std::move(visible));
    if (camera_id == reference_) {
        CameraTruthFrame& f = reference_frames_[truth.index];
        f.index = truth.index;
        f.stamp_ns = truth.stamp_ns;
        f.true_ns = truth.true_ns;
        f.people = truth.people;
    }
    if (keep_ns_ > 0) {
        const Stamp horizon = truth.stamp_ns - keep_ns_;
        while (log.size() > 1 && log[1].first < horizon) log.pop_front();  // keep one before the horizon
        for (auto it = reference_frames_.begin(); it != reference_frames_.end() && it->second.stamp_ns < horizon;)
            it = reference_frames_.erase(it);
    }
}

std::optional<TruthLog::Entry> TruthLog::Find(std::int64_t index, Stamp stamp_ns,
                                              const std::set<std::string>* cameras) const {
    std::lock_guard lock(mutex_);
    const auto fr = reference_frames_.find(index);
    if (fr == reference_frames_.end()) return std::nullopt;
    Entry e;
    e.reference = fr->second;
    for (const auto& [id, log] : visible_) {
        if (cameras && !cameras->count(id)) continue;
        auto it = std::upper_bound(log.begin(), log.end(), stamp_ns, [](Stamp s, const auto& v) { return s < v.first; });
        if (it == log.begin()) continue;  // latest view of this camera at or before the stamp
        --it;
        e.visible.insert(it->second.begin(), it->second.end());
    }
    return e;
}

TruthInstant ReferenceTruth::Instant(const CameraInfo* reference_camera, const Isometry3d& T_world_reference) const {
    TruthInstant ti;
    ti.world = &world;
    ti.reference = &entry.reference;
    ti.reference_camera = reference_camera;
    ti.T_world_reference = T_world_reference;
    ti.visible = entry.visible;
    return ti;
}

std::optional<ReferenceTruth> TruthForOutput(const TruthLog& log, const NodeOutput& out, const WorldTruthAt& world,
                                             const std::set<std::string>* cameras) {
    if (out.camera_id != log.reference_camera() || !world) return std::nullopt;
    auto entry = log.Find(out.frame_index, out.stamp_ns, cameras);
    if (!entry) return std::nullopt;
    auto w = world(entry->reference.true_ns);
    if (!w) return std::nullopt;
    return ReferenceTruth{std::move(*entry), std::move(*w)};
}

}  // namespace percept::eval
