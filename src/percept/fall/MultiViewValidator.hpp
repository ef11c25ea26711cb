#pragma once
/// Merging detections from multiple vantage points (seed thesis Sec. 6.2.3, Eq. 6.2,
/// Algorithm 5, Table 6.3): map-verified detections are clustered by location (every member
/// within cluster_m of every other); every period_s a validation drops detections older than
/// max_age_s, and confirms a cluster as a fallen person when it holds at least min_detections
/// at a rate of at least min_rate_hz. A confirmed location is reported once: later detections
/// within same_person_m of it are absorbed, and so is a second cluster that would be confirmed
/// there (views of one body differ by more than cluster_m, so Eq. 6.2 can hold one person in
/// two clusters).
///
/// MultiViewValidator is the algorithm on explicit times (deterministic: recordings, tests);
/// ValidatorThread runs it concurrently on the wall clock, as on the robot.
#include "percept/core/Time.hpp"

#include <Eigen/Core>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace percept::fall {

struct ValidatorConfig {
    double cluster_m = 1.0;     ///< th (Table 6.3)
    double max_age_s = 60;      ///< t^ (Table 6.3)
    double min_rate_hz = 1.0;   ///< f^ (Table 6.3)
    int min_detections = 5;     ///< n^ (Table 6.3)
    double period_s = 10;       ///< the concurrent thread's period (Sec. 6.2.3)
    /// Detections and clusters within this of a reported fall are the same person and are not
    /// reported again: a lying body is up to ~1.8 m long, and detections of its legs and of its
    /// upper body (other views) fall more than cluster_m apart.
    double same_person_m = 1.5;
};

struct FallDetection {
    Eigen::Vector3d location = Eigen::Vector3d::Zero();  ///< map frame
    Stamp stamp_ns = 0;
    float confidence = 0;
};

struct ConfirmedFall {
    Eigen::Vector3d location = Eigen::Vector3d::Zero();  ///< mean of the cluster's detections
    Stamp confirmed_ns = 0;  ///< the validation that confirmed it
    Stamp first_ns = 0, last_ns = 0;
    int detections = 0;
    double rate_hz = 0;
};

class MultiViewValidator {
public:
    /// Throws percept::Error for non-positive settings.
    explicit MultiViewValidator(ValidatorConfig config = {});
    /// Adds one detection. Non-finite locations are counted and ignored; a detection within
    /// cluster_m of a confirmed fall is absorbed (counted) and starts nothing new.
    void Add(const FallDetection& d);
    /// Algorithm 5 at time `now_ns`; returns the falls confirmed by this call (each reported
    /// once over the validator's life).
    std::vector<ConfirmedFall> Validate(Stamp now_ns);

    const std::vector<ConfirmedFall>& confirmed() const { return confirmed_; }
    std::size_t open_clusters() const { return clusters_.size(); }
    std::size_t absorbed() const { return absorbed_; }
    std::size_t dropped_old() const { return dropped_old_; }
    std::size_t invalid() const { return invalid_; }
    const ValidatorConfig& config() const { return config_; }

private:
    /// Within same_person_m of a reported fall.
    bool NearConfirmed(const Eigen::Vector3d& p) const;
    ValidatorConfig config_;
    std::vector<std::vector<FallDetection>> clusters_;
    std::vector<ConfirmedFall> confirmed_;
    std::size_t absorbed_ = 0, dropped_old_ = 0, invalid_ = 0;
};

/// Runs Validate every period_s on a thread of its own, with the time given by `clock`
/// (default: the system clock in ns). `on_confirmed` is called from that thread.
class ValidatorThread {
public:
    ValidatorThread(ValidatorConfig config, std::function<void(const ConfirmedFall&)> on_confirmed,
                    std::function<Stamp()> clock = {});
    ~ValidatorThread();
    ValidatorThread(const ValidatorThread&) = delete;
    ValidatorThread& operator=(const ValidatorThread&) = delete;
    void Add(const FallDetection& d);
    /// Validates once now (also what the thread does every period), returns the new falls.
    std::vector<ConfirmedFall> ValidateNow();
    std::vector<ConfirmedFall> Confirmed() const;
    void Stop();

private:
    void Run();
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    bool stop_ = false;
    MultiViewValidator validator_;
    std::function<void(const ConfirmedFall&)> on_confirmed_;
    std::function<Stamp()> clock_;
    std::thread thread_;
};

}  // namespace percept::fall
