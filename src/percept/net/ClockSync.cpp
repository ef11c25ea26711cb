#include "percept/net/ClockSync.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace percept::net {

double ClockEstimate::OffsetAt(Stamp master_ns) const {
    return offset_ns + drift_ppm * 1e-6 * static_cast<double>(master_ns - reference_ns);
}

Stamp ClockEstimate::ToMaster(Stamp node_ns) const {
    // m = n − offset(m), solved for m: m = (n − a + b·ref) / (1 + b), written relative to ref.
    const double b = drift_ppm * 1e-6;
    const double rel = (static_cast<double>(node_ns - reference_ns) - offset_ns) / (1.0 + b);
    return reference_ns + static_cast<Stamp>(std::llround(rel));
}

bool ClockEstimator::Add(const ClockSample& s) {
    const double round = static_cast<double>(s.t3 - s.t0);
    const double inside = static_cast<double>(s.t2 - s.t1);
    const double delay = round - inside;
    if (s.t3 < s.t0 || inside < 0 || delay < 0 || delay > options_.max_round_trip_s * 1e9) {
        ++refused_;
        return false;
    }
    if (points_.empty()) origin_ = s.t0;
    Point p;
    p.master_ns = 0.5 * (static_cast<double>(s.t0 - origin_) + static_cast<double>(s.t3 - origin_));
    p.offset_ns = 0.5 * (static_cast<double>(s.t1 - s.t0) + static_cast<double>(s.t2 - s.t3));
    p.delay_ns = delay;
    points_.push_back(p);
    while (points_.size() > options_.window) points_.pop_front();
    while (!points_.empty() && p.master_ns - points_.front().master_ns > options_.window_s * 1e9) points_.pop_front();
    Fit();
    return true;
}

void ClockEstimator::Reset() {
    points_.clear();
    estimate_ = {};
}

void ClockEstimator::Fit() {
    std::vector<Point> kept(points_.begin(), points_.end());
    std::sort(kept.begin(), kept.end(), [](const Point& a, const Point& b) { return a.delay_ns < b.delay_ns; });
    const std::size_t n = kept.size();
    const std::size_t use =
        std::min(n, std::max<std::size_t>(3, static_cast<std::size_t>(std::ceil(options_.keep_fraction * static_cast<double>(n)))));
    kept.resize(use);
    ClockEstimate e;
    e.valid = true;
    e.samples = n;
    e.used = use;
    e.round_trip_ms = kept.front().delay_ns * 1e-6;
    e.bound_ms = 0.5 * e.round_trip_ms;
    // Weighted least squares offset = a + b·(m − ref): an exchange's error is at most half its
    // round trip, so its weight is 1 / (delay/2)², floored at 20 µs.
    double sw = 0, sm = 0;
    for (const Point& p : kept) {
        const double w = 1.0 / std::pow(std::max(0.5 * p.delay_ns, 2e4), 2);
        sw += w;
        sm += w * p.master_ns;
    }
    const double ref = sm / sw;
    double smm = 0, smo = 0, so = 0, tmin = kept.front().master_ns, tmax = tmin;
    for (const Point& p : kept) {
        const double w = 1.0 / std::pow(std::max(0.5 * p.delay_ns, 2e4), 2);
        const double dm = p.master_ns - ref;
        smm += w * dm * dm;
        smo += w * dm * p.offset_ns;
        so += w * p.offset_ns;
        tmin = std::min(tmin, p.master_ns);
        tmax = std::max(tmax, p.master_ns);
    }
    double b = 0;
    e.drift_estimated = use >= 4 && (tmax - tmin) >= options_.drift_span_s * 1e9 && smm > 0;
    if (e.drift_estimated) b = smo / smm;
    const double a = so / sw;
    double rss = 0;
    for (const Point& p : kept) {
        const double w = 1.0 / std::pow(std::max(0.5 * p.delay_ns, 2e4), 2);
        const double r = p.offset_ns - (a + b * (p.master_ns - ref));
        rss += w * r * r;
    }
    const double dof = static_cast<double>(use) - (e.drift_estimated ? 2.0 : 1.0);
    // The residual variance in units of the weights (1 when the errors are as large as the
    // half round trips say); a single exchange leaves only its bound.
    const double scale = dof > 0 ? rss / dof : 1.0;
    e.offset_ns = a;
    e.reference_ns = origin_ + static_cast<Stamp>(std::llround(ref));
    e.drift_ppm = b * 1e6;
    e.offset_sigma_ms = std::sqrt(scale / sw) * 1e-6;
    e.drift_sigma_ppm = e.drift_estimated ? std::sqrt(scale / smm) * 1e6 : 0.0;
    estimate_ = e;
}

}  // namespace percept::net
