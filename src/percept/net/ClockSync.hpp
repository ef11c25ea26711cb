#pragma once
/// Clocks without NTP: the master estimates each node's clock offset and drift from timestamped
/// request/reply exchanges over DDS (Cristian's algorithm with NTP's offset and delay, and
/// NTP's preference for the exchanges with the shortest round trip), and maps the node's
/// stamps onto its own clock. docs/network.md gives the method and its limits.

#include "percept/core/Time.hpp"

#include <cstddef>
#include <deque>

namespace percept::net {

/// One exchange: t0 master sends, t1 node receives, t2 node answers (node clock), t3 master
/// receives (master clock).
struct ClockSample {
    Stamp t0 = 0, t1 = 0, t2 = 0, t3 = 0;
};

/// A node's clock against the master's: offset(m) = node clock − master clock at master time m
/// = offset_ns + drift_ppm·1e-6·(m − reference_ns).
struct ClockEstimate {
    bool valid = false;
    double offset_ns = 0;
    Stamp reference_ns = 0;
    double drift_ppm = 0;
    bool drift_estimated = false;  ///< false until the exchanges span ClockOptions::drift_span_s
    double offset_sigma_ms = 0;    ///< statistical (from the fit's residuals)
    double drift_sigma_ppm = 0;
    double bound_ms = 0;           ///< half the shortest round trip: the error an asymmetric path could hide
    double round_trip_ms = 0;      ///< the shortest round trip in the window
    std::size_t samples = 0;       ///< exchanges in the window
    std::size_t used = 0;          ///< ... of which the fit used (the shortest round trips)

    /// node clock − master clock at master time m (ns).
    double OffsetAt(Stamp master_ns) const;
    /// A stamp of the node's clock on the master's clock.
    Stamp ToMaster(Stamp node_ns) const;
    /// A stamp on the master's clock, by the offset at `arrival_ns` (master clock): what the
    /// master applies. Over one latency the drift moves the offset by nanoseconds, and it needs
    /// no stamp near the clock's time (a replayed recording's stamps are not).
    Stamp Correct(Stamp node_ns, Stamp arrival_ns) const {
        return node_ns - static_cast<Stamp>(OffsetAt(arrival_ns));
    }
};

struct ClockOptions {
    std::size_t window = 64;     ///< exchanges kept (the newest)
    double window_s = 120;       ///< ... and none older than this
    double keep_fraction = 0.5;  ///< the fit uses this share of them, those with the shortest round trips
    double drift_span_s = 5;     ///< drift is fitted once the kept exchanges span this long
    double max_round_trip_s = 1; ///< longer exchanges are refused
};

class ClockEstimator {
public:
    explicit ClockEstimator(ClockOptions options = {}) : options_(options) {}
    /// Adds one exchange and refits; false (and nothing changes) when it is impossible: a
    /// negative round trip, t3 before t0, or a round trip over max_round_trip_s.
    bool Add(const ClockSample& s);
    const ClockEstimate& estimate() const { return estimate_; }
    std::size_t refused() const { return refused_; }
    /// Forgets everything (the node restarted: its clock may be another).
    void Reset();

private:
    struct Point {
        double master_ns;  // (t0 + t3) / 2, from origin_ (doubles keep ns this way)
        double offset_ns;  // ((t1 − t0) + (t2 − t3)) / 2
        double delay_ns;   // (t3 − t0) − (t2 − t1)
    };
    void Fit();
    ClockOptions options_;
    std::deque<Point> points_;
    Stamp origin_ = 0;
    ClockEstimate estimate_;
    std::size_t refused_ = 0;
};

}  // namespace percept::net
