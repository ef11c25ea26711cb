#include "percept/track/PeopleTracker.hpp"

#include "percept/core/Error.hpp"
#include "percept/track/Hungarian.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace percept::track {

PeopleTracker::PeopleTracker(PeopleTrackerConfig config) : config_(config) {
    PERCEPT_ENSURE(config_.gate_probability > 0 && config_.gate_probability < 1, "gate_probability must be in (0, 1)");
    PERCEPT_ENSURE(config_.confirm_hits >= 1, "confirm_hits must be at least 1");
    PERCEPT_ENSURE(config_.timeout_s > 0 && config_.confirm_window_s > 0 && config_.report_timeout_s > 0,
                   "timeouts must be positive");
    PERCEPT_ENSURE(config_.position_sigma_m > 0 && config_.height_sigma_m > 0, "noise sigmas must be positive");
    gate_chi2_ = -2.0 * std::log(1.0 - config_.gate_probability);  // chi-square quantile, 2 dof
}

void PeopleTracker::Predict(State& s, Stamp t) const {
    const double dt = std::max(0.0, ToSeconds(t - s.t_ns));
    if (dt <= 0) return;
    s.kf.Predict(dt);
    s.height_var += 0.01 * dt;  // heights change slowly (bending, sitting)
    s.t_ns = t;
}

void PeopleTracker::Process(Stamp stamp_ns, const std::vector<WorldDetection>& detections) {
    if (stamp_ns < newest_ns_) {  // never applied backwards: dropped and counted
        ++stats_.late_inputs;
        stats_.late_detections += detections.size();
        return;
    }
    const Stamp t = stamp_ns;
    newest_ns_ = t;
    RemoveStale(t);
    std::vector<WorldDetection> dets;
    for (const auto& d : detections) {
        ++stats_.detections;
        if (!d.position.allFinite() || !std::isfinite(d.height_m) || !std::isfinite(d.range_m)) {
            ++stats_.nonfinite;
            continue;
        }
        dets.push_back(d);
    }
    for (auto& s : tracks_) Predict(s, t);
    if (dets.empty()) return;

    std::vector<bool> used(dets.size(), false);
    if (!tracks_.empty()) {
        for (const auto& [i, k] : AssignWithGate(Costs(dets), gate_chi2_)) {
            used[static_cast<std::size_t>(k)] = true;
            Update(tracks_[static_cast<std::size_t>(i)], dets[static_cast<std::size_t>(k)], t);
        }
    }
    // New tracks from the rest, unless next to an existing track.
    for (std::size_t k = 0; k < dets.size(); ++k) {
        if (used[k]) continue;
        const bool near = std::any_of(tracks_.begin(), tracks_.end(), [&](const State& s) {
            return (s.kf.position() - dets[k].position).norm() < config_.new_track_min_distance_m;
        });
        if (near) {
            ++stats_.suppressed;
            continue;
        }
        Start(dets[k], t);
    }
}

void PeopleTracker::RemoveStale(Stamp t) {
    const auto gone = [&](const State& s) {
        const double unseen = ToSeconds(t - s.last_ns);
        if (s.id < 0) return ToSeconds(t - s.first_ns) > config_.confirm_window_s && unseen > 0;
        return unseen > config_.timeout_s;
    };
    const std::size_t before = tracks_.size();
    tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), gone), tracks_.end());
    stats_.removed += before - tracks_.size();
}

double PeopleTracker::Sigma(const WorldDetection& d) const {
    return config_.position_sigma_m + config_.position_sigma_per_m * std::max(0.0, d.range_m);
}

Eigen::MatrixXd PeopleTracker::Costs(const std::vector<WorldDetection>& dets) const {
    const double kNever = std::numeric_limits<double>::infinity();
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(tracks_.size()), static_cast<Eigen::Index>(dets.size()));
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
        for (std::size_t k = 0; k < dets.size(); ++k) {
            const double r = Sigma(dets[k]);
            const double m2 = tracks_[i].kf.Mahalanobis2(dets[k].position, Eigen::Matrix2d::Identity() * r * r);
            cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = std::isfinite(m2) ? m2 : kNever;
        }
    }
    return cost;
}

void PeopleTracker::Update(State& s, const WorldDetection& d, Stamp t) {
    const double r = Sigma(d);
    s.kf.Update(d.position, Eigen::Matrix2d::Identity() * r * r);
    const double hr = config_.height_sigma_m * config_.height_sigma_m;
    const double kh = s.height_var / (s.height_var + hr);
    s.height += kh * (d.height_m - s.height);
    s.height_var *= (1 - kh);
    s.last_ns = t;
    ++s.hits;
    const float c = std::isfinite(d.confidence) ? d.confidence : 0.0f;
    s.confidence = 0.8f * s.confidence + 0.2f * c;
    if (s.id < 0 && s.hits >= config_.confirm_hits) {
        s.id = next_id_++;
        ++stats_.confirmed;
    }
    ++stats_.associated;
}

void PeopleTracker::Start(const WorldDetection& d, Stamp t) {
    const double r = Sigma(d);
    MotionModelConfig motion;
    motion.accel_variance = config_.acceleration_sigma * config_.acceleration_sigma;
    motion.initial_velocity_sigma = 1.0;  // walking speed is unknown: ~1 m/s
    State s{KalmanFilterT<2>(d.position, Eigen::Matrix2d::Identity() * r * r, motion)};
    s.height = d.height_m;
    s.height_var = config_.height_sigma_m * config_.height_sigma_m;
    s.t_ns = s.first_ns = s.last_ns = t;
    s.hits = 1;
    s.confidence = std::isfinite(d.confidence) ? d.confidence : 0.0f;
    if (config_.confirm_hits <= 1) {
        s.id = next_id_++;
        ++stats_.confirmed;
    }
    tracks_.push_back(s);
    ++stats_.started;
}

std::vector<Track> PeopleTracker::Tracks(Stamp now_ns) const {
    std::vector<Track> out;
    for (const auto& s : tracks_) {
        if (s.id < 0 || ToSeconds(now_ns - s.last_ns) > config_.report_timeout_s) continue;
        State p = s;
        Predict(p, now_ns);
        Track tr;
        tr.id = s.id;
        tr.position = Eigen::Vector3d(p.kf.position().x(), p.kf.position().y(), 0);
        tr.velocity = Eigen::Vector3d(p.kf.velocity().x(), p.kf.velocity().y(), 0);
        tr.height_m = p.height;
        tr.first_seen_ns = s.first_ns;
        tr.last_seen_ns = s.last_ns;
        tr.confidence = s.confidence;
        out.push_back(tr);
    }
    std::sort(out.begin(), out.end(), [](const Track& a, const Track& b) { return a.id < b.id; });
    return out;
}

}  // namespace percept::track
