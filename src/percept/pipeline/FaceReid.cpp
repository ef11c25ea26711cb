#include "percept/pipeline/FaceReid.hpp"

#include "percept/reid/Gallery.hpp"

#include <limits>

namespace percept::pipeline {

std::optional<Eigen::Vector3d> TrackHead(const Track& track) {
    if (!track.skeleton) return std::nullopt;
    const Skeleton3D& s = *track.skeleton;
    if (s[Joint::kNose].valid) return s[Joint::kNose].position;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const Joint j : {Joint::kLeftEye, Joint::kRightEye, Joint::kLeftEar, Joint::kRightEar})
        if (s[j].valid) sum += s[j].position, ++n;
    if (n == 0) return std::nullopt;
    return Eigen::Vector3d(sum / n);
}

FaceReid::FaceReid(const FaceReidConfig& config) : config_(config), identifier_(config.identifier) {
    if (config.gallery.empty()) return;
    for (auto& k : reid::Gallery(config.gallery, reid::Gallery::Mode::kReadOnly).Load()) identifier_.AddKnown(std::move(k));
}

void FaceReid::Update(const NodeOutput& out, const std::vector<Track>& tracks) {
    std::set<std::int64_t> live;
    for (const Track& t : tracks) live.insert(t.id);
    for (auto it = seen_.begin(); it != seen_.end();) {
        if (live.count(*it)) {
            ++it;
            continue;
        }
        identifier_.EndTrack(static_cast<reid::TrackKey>(*it));
        ++stats_.tracks_ended;
        it = seen_.erase(it);
    }
    for (const FaceObservation& f : out.faces) {
        ++stats_.faces;
        const Eigen::Vector3d head = out.T_world_cam * f.head_cam;
        const Track* best = nullptr;
        double best_d = std::numeric_limits<double>::infinity(), second = best_d;
        for (const Track& t : tracks)
            if (const auto h = TrackHead(t)) {
                const double d = (*h - head).norm();
                if (d < best_d) second = best_d, best_d = d, best = &t;
                else if (d < second) second = d;
            }
        if (!best || !(best_d <= config_.head_gate_m)) {
            ++stats_.unassigned;
            continue;
        }
        if (second <= config_.head_gate_m) {
            ++stats_.ambiguous;
            continue;
        }
        identifier_.Observe(static_cast<reid::TrackKey>(best->id), f.descriptor);
        seen_.insert(best->id);
        ++stats_.assigned;
    }
}

void FaceReid::Label(std::vector<Track>& tracks) const {
    for (Track& t : tracks) {
        const auto id = identifier_.Identity(static_cast<reid::TrackKey>(t.id));
        if (!id || id->state == reid::TrackIdentity::State::kUndecided) continue;
        t.stable_id = id->identity;
        t.name = identifier_.known().at(id->identity).name;
    }
}

}  // namespace percept::pipeline
