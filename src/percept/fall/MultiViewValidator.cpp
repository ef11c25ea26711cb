#include "percept/fall/MultiViewValidator.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>
#include <chrono>

namespace percept::fall {

MultiViewValidator::MultiViewValidator(ValidatorConfig config) : config_(config) {
    PERCEPT_ENSURE(config_.cluster_m > 0 && config_.max_age_s > 0 && config_.min_rate_hz > 0 &&
                       config_.min_detections >= 1 && config_.period_s > 0 && config_.same_person_m >= 0,
                   "multi-view validator: cluster_m, max_age_s, min_rate_hz, period_s must be > 0, "
                   "same_person_m >= 0 and min_detections >= 1");
}

bool MultiViewValidator::NearConfirmed(const Eigen::Vector3d& p) const {
    const double same2 = config_.same_person_m * config_.same_person_m;
    return std::any_of(confirmed_.begin(), confirmed_.end(),
                       [&](const ConfirmedFall& f) { return (f.location - p).head<2>().squaredNorm() < same2; });
}

void MultiViewValidator::Add(const FallDetection& d) {
    if (!d.location.head<2>().allFinite()) {
        ++invalid_;
        return;
    }
    const double th2 = config_.cluster_m * config_.cluster_m;
    auto near = [&](const Eigen::Vector3d& a) { return (a - d.location).head<2>().squaredNorm() < th2; };
    if (NearConfirmed(d.location)) {
        ++absorbed_;
        return;
    }
    // Eq. 6.2: every member of a cluster within th of every other.
    for (auto& c : clusters_)
        if (std::all_of(c.begin(), c.end(), [&](const FallDetection& m) { return near(m.location); })) {
            c.push_back(d);
            return;
        }
    clusters_.push_back({d});
}

std::vector<ConfirmedFall> MultiViewValidator::Validate(Stamp now_ns) {
    std::vector<ConfirmedFall> out;
    const Stamp max_age = FromSeconds(config_.max_age_s);
    for (std::size_t ci = 0; ci < clusters_.size();) {
        auto& c = clusters_[ci];
        // Algorithm 5, lines 3-7: of two detections more than t^ apart the older goes; and
        // none older than t^ stays.
        Stamp newest = now_ns;
        for (const auto& d : c) newest = std::max(newest, d.stamp_ns);
        const auto old = std::remove_if(c.begin(), c.end(), [&](const FallDetection& d) {
            return newest - d.stamp_ns > max_age;
        });
        dropped_old_ += static_cast<std::size_t>(c.end() - old);
        c.erase(old, c.end());
        if (c.empty()) {
            clusters_.erase(clusters_.begin() + static_cast<std::ptrdiff_t>(ci));
            continue;
        }
        // Lines 8-14: rate and cardinality.
        Stamp tm = c.front().stamp_ns, tM = tm;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const auto& d : c) {
            tm = std::min(tm, d.stamp_ns), tM = std::max(tM, d.stamp_ns);
            sum += d.location;
        }
        const double span = ToSeconds(tM - tm);
        const double rate = span > 0 ? double(c.size()) / span : double(c.size());
        if (static_cast<int>(c.size()) >= config_.min_detections && rate >= config_.min_rate_hz) {
            const Eigen::Vector3d location = sum / double(c.size());
            // Another cluster of the same person (Eq. 6.2 keeps clusters tight, and views of one
            // body differ by more than th) that is confirmed already: absorbed, not reported again.
            if (NearConfirmed(location)) {
                absorbed_ += c.size();
                clusters_.erase(clusters_.begin() + static_cast<std::ptrdiff_t>(ci));
                continue;
            }
            ConfirmedFall f;
            f.location = location;
            f.confirmed_ns = now_ns;
            f.first_ns = tm, f.last_ns = tM;
            f.detections = static_cast<int>(c.size());
            f.rate_hz = rate;
            confirmed_.push_back(f);
            out.push_back(f);
            clusters_.erase(clusters_.begin() + static_cast<std::ptrdiff_t>(ci));
            continue;
        }
        ++ci;
    }
    return out;
}

ValidatorThread::ValidatorThread(ValidatorConfig config, std::function<void(const ConfirmedFall&)> on_confirmed,
                                 std::function<Stamp()> clock)
    : validator_(config), on_confirmed_(std::move(on_confirmed)), clock_(std::move(clock)) {
    if (!clock_)
        clock_ = [] {
            return static_cast<Stamp>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::system_clock::now().time_since_epoch())
                                          .count());
        };
    thread_ = std::thread([this] { Run(); });
}

ValidatorThread::~ValidatorThread() { Stop(); }

void ValidatorThread::Stop() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void ValidatorThread::Add(const FallDetection& d) {
    std::lock_guard lock(mutex_);
    validator_.Add(d);
}

std::vector<ConfirmedFall> ValidatorThread::ValidateNow() {
    std::vector<ConfirmedFall> found;
    {
        std::lock_guard lock(mutex_);
        found = validator_.Validate(clock_());
    }
    if (on_confirmed_)
        for (const auto& f : found) on_confirmed_(f);
    return found;
}

std::vector<ConfirmedFall> ValidatorThread::Confirmed() const {
    std::lock_guard lock(mutex_);
    return validator_.confirmed();
}

void ValidatorThread::Run() {
    const auto period = std::chrono::duration<double>(validator_.config().period_s);
    std::unique_lock lock(mutex_);
    while (!stop_) {
        if (cv_.wait_for(lock, period, [this] { return stop_; })) break;
        lock.unlock();
        ValidateNow();
        lock.lock();
    }
}

}  // namespace percept::fall
