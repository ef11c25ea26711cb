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
    Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
    F(0, 2) = F(1, 3) = dt;
    // Discrete white-noise acceleration (per axis: [dt^4/4, dt^3/2; dt^3/2, dt^2] q).
    const double q = config_.acceleration_sigma * config_.acceleration_sigma;
    Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
    for (int a = 0; a < 2; ++a) {
        Q(a, a) = dt * dt * dt * dt / 4 * q;
        Q(a, a + 2) = Q(a + 2, a) = dt * dt * dt / 2 * q;
        Q(a + 2, a + 2) = dt * dt * q;
    }
    s.x = F * s.x;
    s.P = F * s.P * F.transpose() + Q;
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
            return (s.x.head<2>() - dets[k].position).norm() < config_.new_track_min_distance_m;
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
        const Eigen::Matrix2d P = tracks_[i].P.topLeftCorner<2, 2>();
        for (std::size_t k = 0; k < dets.size(); ++k) {
            const double r = Sigma(dets[k]);
            const Eigen::Matrix2d S = P + Eigen::Matrix2d::Identity() * r * r;
            const Eigen::Vector2d v = dets[k].position - tracks_[i].x.head<2>();
            const double m2 = v.dot(S.ldlt().solve(v));
            cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = std::isfinite(m2) ? m2 : kNever;
        }
    }
    return cost;
}

void PeopleTracker::Update(State& s, const WorldDetection& d, Stamp t) {
    const double r = Sigma(d);
    Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
    H(0, 0) = H(1, 1) = 1;
    const Eigen::Matrix2d S = H * s.P * H.transpose() + Eigen::Matrix2d::Identity() * r * r;
    const Eigen::Matrix<double, 4, 2> K = s.P * H.transpose() * S.inverse();
    s.x += K * (d.position - s.x.head<2>());
    s.P = (Eigen::Matrix4d::Identity() - K * H) * s.P;
    s.P = 0.5 * (s.P + s.P.transpose());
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
    State s;
    s.x << d.position.x(), d.position.y(), 0, 0;
    const double r = Sigma(d);
    s.P = Eigen::Matrix4d::Zero();
    s.P(0, 0) = s.P(1, 1) = r * r;
    s.P(2, 2) = s.P(3, 3) = 1.0;  // walking speed is unknown: ~1 m/s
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
        tr.position = Eigen::Vector3d(p.x(0), p.x(1), 0);
        tr.velocity = Eigen::Vector3d(p.x(2), p.x(3), 0);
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
