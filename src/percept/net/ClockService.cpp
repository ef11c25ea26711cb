#include "percept/net/ClockService.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"

namespace percept::net {

Stamp SystemNowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

ClockMaster::ClockMaster(Bus& bus, std::chrono::milliseconds period, ClockOptions options, ClockFn now)
    : requests_(bus), replies_(bus), period_(period), options_(options), now_(std::move(now)) {
    thread_ = std::thread([this] { Loop(); });
}

ClockMaster::~ClockMaster() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
}

void ClockMaster::Loop() {
    std::int64_t seq = 0;
    auto next = std::chrono::steady_clock::now();
    while (running_) {
        try {
            if (std::chrono::steady_clock::now() >= next || poke_.exchange(false)) {
                requests_.Publish({++seq, now_()});
                next += period_;
                if (next < std::chrono::steady_clock::now()) next = std::chrono::steady_clock::now() + period_;
            }
            const auto wait = std::min(std::chrono::duration_cast<std::chrono::milliseconds>(next - std::chrono::steady_clock::now()),
                                       std::chrono::milliseconds(10));
            if (!replies_.Wait(std::max(wait, std::chrono::milliseconds(1)))) continue;
            const Stamp t3 = now_();
            for (const ClockReply& r : replies_.Take()) {
                // Only answers to the newest request: an older one waited in a queue somewhere.
                if (r.seq != seq) continue;
                std::lock_guard<std::mutex> lock(mutex_);
                if (reset_.erase(r.node)) nodes_.erase(r.node);
                auto it = nodes_.try_emplace(r.node, options_).first;
                it->second.Add({r.master_send_ns, r.node_receive_ns, r.node_send_ns, t3});
            }
        } catch (const Error& e) {
            log::WarnLimited("clock-master", 5.0, "network: clock exchange: {}", e.what());
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }
}

ClockEstimate ClockMaster::Estimate(const std::string& node) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = nodes_.find(node);
    return it == nodes_.end() ? ClockEstimate{} : it->second.estimate();
}

void ClockMaster::Reset(const std::string& node) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        reset_.insert(node);
    }
    Poke();
}

std::size_t ClockMaster::refused() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const auto& [name, e] : nodes_) n += e.refused();
    return n;
}

ClockResponder::ClockResponder(Bus& bus, std::string node, ClockFn now)
    : requests_(bus), replies_(bus), node_(std::move(node)), now_(std::move(now)) {
    thread_ = std::thread([this] { Loop(); });
}

ClockResponder::~ClockResponder() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
}

void ClockResponder::Loop() {
    while (running_) {
        try {
            if (!requests_.Wait(std::chrono::milliseconds(50))) continue;
            const Stamp t1 = now_();
            const auto got = requests_.Take();
            if (got.empty()) continue;
            const ClockRequest& r = got.back();  // the newest; older ones are stale
            replies_.Publish({node_, r.seq, r.master_send_ns, t1, now_()});
            ++answered_;
        } catch (const Error& e) {
            log::WarnLimited("clock-node", 5.0, "network: clock exchange: {}", e.what());
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }
}

}  // namespace percept::net
