#pragma once
/// The master's people tracker (Munaro & Menegatti 2014, as in OpenPTrack): detections from every
/// camera in the world frame, global-nearest-neighbour association (Hungarian on Mahalanobis
/// distances, gated at a chi-square probability), a constant-velocity Kalman filter on the
/// ground-plane position and a filter on the height per track, confirmation after n
/// detections, removal after a timeout, a stable id per track. Cameras need not be
/// synchronized: each camera's detections are processed at their own stamp (the filters predict
/// to it), in the order the master gives them.
#include "percept/core/Time.hpp"
#include "percept/core/Track.hpp"
#include "percept/track/KalmanFilter.hpp"
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace percept::track {

struct PeopleTrackerConfig {
    /// Gate: a detection may join a track when its Mahalanobis distance is within the chi-square
    /// quantile of this probability (2 degrees of freedom: -2 ln(1 - p)).
    double gate_probability = 0.999;
    double acceleration_sigma = 1.5;   ///< white-noise acceleration of people (m/s^2)
    double position_sigma_m = 0.08;    ///< detection position noise at 0 m ...
    double position_sigma_per_m = 0.02;  ///< ... growing with the range to the camera
    double height_sigma_m = 0.05;      ///< detection height noise
    int confirm_hits = 3;              ///< detections before a track is reported
    double confirm_window_s = 1.0;     ///< a tentative track not confirmed within this is dropped
    double timeout_s = 2.0;            ///< a confirmed track unseen this long is removed ...
    /// ... but reported only while seen within this (a coasting track is kept to re-associate
    /// the person, not shown where the person may no longer be)
    double report_timeout_s = 0.5;
    /// A detection that joins no track but lies this close to one starts no new track (another
    /// camera's view of the same person, outside the gate).
    double new_track_min_distance_m = 0.5;
};

/// A detection in the world frame.
struct WorldDetection {
    Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< on the floor (x, y)
    double height_m = 0;
    double range_m = 0;       ///< distance from the camera (for the noise)
    float confidence = 0;     ///< classifier score (NaN: unclassified)
};

struct PeopleTrackerStats {
    std::size_t detections = 0, associated = 0, started = 0, confirmed = 0, removed = 0, suppressed = 0;
    std::size_t nonfinite = 0;  ///< detections with NaN/inf values: ignored
    std::size_t late_inputs = 0;      ///< inputs older than the newest processed: dropped
    std::size_t late_detections = 0;  ///< the detections they held
};

class PeopleTracker {
public:
    explicit PeopleTracker(PeopleTrackerConfig config = {});
    /// One camera's detections at `stamp_ns`. Stamps must not decrease (the master orders
    /// them); an input older than the newest one processed is dropped and counted in
    /// stats().late_inputs, never applied backwards (equal stamps are fine).
    void Process(Stamp stamp_ns, const std::vector<WorldDetection>& detections);
    /// The confirmed tracks seen within report_timeout_s of `now_ns` (position on the floor,
    /// z = 0), predicted to `now_ns` if later than their last update; sorted by id.
    std::vector<Track> Tracks(Stamp now_ns) const;
    /// Confirmed and tentative tracks held.
    std::size_t size() const { return tracks_.size(); }
    const PeopleTrackerStats& stats() const { return stats_; }
    const PeopleTrackerConfig& config() const { return config_; }
    double gate_chi2() const { return gate_chi2_; }

private:
    struct State {
        KalmanFilterT<2> kf;     // floor position and velocity
        double height = 0, height_var = 0;
        Stamp t_ns = 0, first_ns = 0, last_ns = 0;
        int hits = 0;
        std::int64_t id = -1;    // -1 while tentative
        float confidence = 0;
    };
    void Predict(State& s, Stamp t) const;
    /// Drops tentative tracks not confirmed in time and confirmed ones unseen too long.
    void RemoveStale(Stamp t);
    /// The measurement noise of a detection (grows with its range).
    double Sigma(const WorldDetection& d) const;
    /// Squared Mahalanobis distances, tracks x detections (infinity: never assigned).
    Eigen::MatrixXd Costs(const std::vector<WorldDetection>& dets) const;
    /// The Kalman update of a track with an assigned detection; confirms it after confirm_hits.
    void Update(State& s, const WorldDetection& d, Stamp t);
    /// A new (tentative) track at a detection.
    void Start(const WorldDetection& d, Stamp t);
    PeopleTrackerConfig config_;
    double gate_chi2_;
    std::vector<State> tracks_;
    std::int64_t next_id_ = 1;
    Stamp newest_ns_ = 0;
    PeopleTrackerStats stats_;
};

}  // namespace percept::track
