#pragma once
/// The clock exchange over DDS: the master's side sends a ClockRequest every `period` and
/// feeds each node's replies to that node's ClockEstimator; the node's side answers each request
/// at once with its own clock. Both run on their own thread, so a busy main loop does not
/// lengthen the round trips (and with them the error bound).

#include "percept/net/Bus.hpp"
#include "percept/net/ClockSync.hpp"

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace percept::net {

/// A clock: nanoseconds since the epoch (system_clock by default).
using ClockFn = std::function<Stamp()>;
Stamp SystemNowNs();

class ClockMaster {
public:
    ClockMaster(Bus& bus, std::chrono::milliseconds period = std::chrono::milliseconds(500), ClockOptions options = {},
                ClockFn now = SystemNowNs);
    ~ClockMaster();
    ClockMaster(const ClockMaster&) = delete;
    ClockMaster& operator=(const ClockMaster&) = delete;
    /// The node's current estimate (invalid when none of its replies came yet).
    ClockEstimate Estimate(const std::string& node) const;
    /// Forgets a node's exchanges (it restarted), once its next reply comes: until then the old
    /// estimate stands (most often the same clock), so its outputs need not wait.
    void Reset(const std::string& node);
    /// Sends a request now rather than at the next period (a node just appeared).
    void Poke() { poke_ = true; }
    /// Replies refused as impossible, over all nodes.
    std::size_t refused() const;

private:
    void Loop();
    Publisher<ClockRequest> requests_;
    Subscriber<ClockReply> replies_;
    std::chrono::milliseconds period_;
    ClockOptions options_;
    ClockFn now_;
    mutable std::mutex mutex_;
    std::map<std::string, ClockEstimator> nodes_;
    std::set<std::string> reset_;
    std::atomic<bool> running_{true}, poke_{false};
    std::thread thread_;
};

class ClockResponder {
public:
    /// Answers as `node` with the clock `now` (a test may give it an offset and a drift).
    ClockResponder(Bus& bus, std::string node, ClockFn now = SystemNowNs);
    ~ClockResponder();
    ClockResponder(const ClockResponder&) = delete;
    ClockResponder& operator=(const ClockResponder&) = delete;
    std::size_t answered() const { return answered_; }

private:
    void Loop();
    Subscriber<ClockRequest> requests_;
    Publisher<ClockReply> replies_;
    std::string node_;
    ClockFn now_;
    std::atomic<std::size_t> answered_{0};
    std::atomic<bool> running_{true};
    std::thread thread_;
};

}  // namespace percept::net
