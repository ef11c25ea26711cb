#pragma once
/// Faults injected at the transport boundary, for tests and for trying a set-up before the LAN
/// does it: each message taken from the network is lost with probability `loss`, repeated with
/// probability `duplicate`, held `delay_ms`, and with probability `reorder` held up to
/// `reorder_ms` more (so it arrives after newer ones). Seeded, so a run can be repeated.

#include "percept/core/Error.hpp"

#include <chrono>
#include <cstdint>
#include <queue>
#include <random>
#include <vector>

namespace percept::net {

struct FaultOptions {
    double loss = 0, duplicate = 0, reorder = 0;
    double delay_ms = 0, reorder_ms = 70;
    std::uint32_t seed = 1;
    bool any() const { return loss > 0 || duplicate > 0 || reorder > 0 || delay_ms > 0; }
    /// Throws percept::Error naming the bad value (probabilities in [0, 1], delays in [0, 10 s]).
    void Validate() const {
        for (const auto& [v, name] : {std::pair{loss, "loss"}, {duplicate, "duplicate"}, {reorder, "reorder"}}) {
            if (!(v >= 0 && v <= 1)) PERCEPT_THROW("injected {} is a probability in [0, 1], not {}", name, v);
        }
        for (const auto& [v, name] : {std::pair{delay_ms, "delay"}, {reorder_ms, "reorder delay"}}) {
            if (!(v >= 0 && v <= 10000)) PERCEPT_THROW("injected {} is 0..10000 ms, not {}", name, v);
        }
    }
};

struct FaultStats {
    std::size_t in = 0, lost = 0, duplicated = 0, reordered = 0, out = 0;
};

template <typename T>
class FaultInjector {
public:
    using Clock = std::chrono::steady_clock;
    explicit FaultInjector(FaultOptions options) : options_(options), rng_(options.seed) { options_.Validate(); }

    void Push(T message, Clock::time_point now = Clock::now()) {
        ++stats_.in;
        if (Chance(options_.loss)) {
            ++stats_.lost;
            return;
        }
        const bool twice = Chance(options_.duplicate);
        if (twice) {
            ++stats_.duplicated;
            Hold(message, now);
        }
        Hold(std::move(message), now);
    }
    /// The messages due by `now`, in the order they are due.
    std::vector<T> Pop(Clock::time_point now = Clock::now()) {
        std::vector<T> out;
        while (!held_.empty() && held_.top().due <= now) {
            out.push_back(std::move(const_cast<Held&>(held_.top()).message));
            held_.pop();
        }
        stats_.out += out.size();
        return out;
    }
    /// Everything still held, due or not (at the end of a run).
    std::vector<T> Flush() { return Pop(Clock::time_point::max()); }
    std::size_t held() const { return held_.size(); }
    const FaultStats& stats() const { return stats_; }

private:
    struct Held {
        Clock::time_point due;
        std::uint64_t order;
        T message;
        bool operator>(const Held& o) const { return due != o.due ? due > o.due : order > o.order; }
    };
    bool Chance(double p) { return p > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p; }
    void Hold(T message, Clock::time_point now) {
        double ms = options_.delay_ms;
        if (Chance(options_.reorder)) {
            ++stats_.reordered;
            ms += std::uniform_real_distribution<double>(0, options_.reorder_ms)(rng_);
        }
        held_.push({now + std::chrono::microseconds(static_cast<std::int64_t>(ms * 1000)), order_++, std::move(message)});
    }
    FaultOptions options_;
    std::mt19937 rng_;
    std::priority_queue<Held, std::vector<Held>, std::greater<Held>> held_;
    std::uint64_t order_ = 0;
    FaultStats stats_;
};

}  // namespace percept::net
