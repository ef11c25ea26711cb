#include "percept/pipeline/FaceReid.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/reid/Gallery.hpp"

#include <filesystem>

#include <limits>

namespace percept::pipeline {

std::optional<Eigen::Vector3d> TrackHead(const Track& track) {
    if (!track.skeleton) return std::nullopt;
    const Skeleton3D& s = *track.skeleton;
    if (s[Joint::kNose].valid) return s[Joint::kNose].position;
    return s.MeanPosition({Joint::kLeftEye, Joint::kRightEye, Joint::kLeftEar, Joint::kRightEar});
}

FaceReid::FaceReid(const FaceReidConfig& config) : config_(config), identifier_(config.identifier) {
    if (config.save_gallery && config.gallery.empty())
        PERCEPT_THROW("faces: save_gallery needs a gallery file to write to (faces.gallery)");
    if (config.gallery.empty()) return;
    // A gallery to be saved may not exist yet: it is created at the end.
    if (config.save_gallery && !std::filesystem::exists(config.gallery)) return;
    for (auto& k : reid::Gallery(config.gallery, reid::Gallery::Mode::kReadOnly).Load()) identifier_.AddKnown(std::move(k));
}

void FaceReid::SaveGallery() {
    if (!config_.save_gallery) return;
    stats_.saved = 0;
    stats_.save_error.clear();
    try {
        reid::Gallery g(config_.gallery, reid::Gallery::Mode::kReadWrite);
        for (const auto& k : identifier_.Snapshot()) {
            if (k.faces.empty()) continue;
            g.Save(k);
            ++stats_.saved;
        }
        log::Info("faces: {} identities saved to {}", stats_.saved, config_.gallery);
    } catch (const Error& e) {
        stats_.save_error = e.what();
        log::Error("faces: the gallery {} was not saved: {}", config_.gallery, e.what());
    }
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
        const Eigen::Vector3d origin = out.T_world_cam.translation(), dir = out.T_world_cam.linear() * f.head_cam;
        const Track* best = nullptr;
        double best_d = std::numeric_limits<double>::infinity(), second = best_d;
        for (const Track& t : tracks)
            if (const auto h = TrackHead(t)) {
                double d = (*h - head).norm();
                if (f.ray) {  // a camera without depth: the head's distance from the ray, in front of it
                    const double along = (*h - origin).dot(dir);
                    d = along > 0.1 ? (*h - origin - along * dir).norm() : std::numeric_limits<double>::infinity();
                }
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
