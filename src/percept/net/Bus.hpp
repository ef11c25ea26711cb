#pragma once
/// percept's messages over Eclipse Cyclone DDS (docs/network.md): a Bus (one DDS participant
/// in a domain and partition), typed publishers and subscribers for NodeOutput, the master's
/// tracks and node heartbeats, each topic with the QoS docs/network.md gives. DDS headers stay
/// in the .cpp. A subscriber decodes and checks every sample; a malformed one is counted and
/// dropped, never handed on.

#include "percept/core/Track.hpp"
#include "percept/net/Messages.hpp"

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace percept::net {

struct BusConfig {
    int domain = 0;                   ///< DDS domain id (0..230)
    std::string partition = "percept";  ///< installations on one LAN use different partitions
    /// Tracks on ROS 2's terms: outside the partition (ROS 2 uses none), so that ROS 2 nodes of
    /// the same domain subscribe to /percept/tracks; the domain alone then keeps installations apart.
    bool ros2 = false;
};

class Bus {
public:
    /// Throws percept::Error when the domain id or partition is invalid or DDS cannot start.
    explicit Bus(BusConfig config = {});
    ~Bus();
    Bus(const Bus&) = delete;
    Bus& operator=(const Bus&) = delete;
    const BusConfig& config() const { return config_; }

    struct Impl;
    Impl& impl() const { return *impl_; }

private:
    BusConfig config_;
    std::unique_ptr<Impl> impl_;
};

/// Publishes T (NodeOutput, TracksMessage, NodeStatus, NetworkCalibrationMessage, ClockRequest or
/// ClockReply) on its topic.
template <typename T>
class Publisher {
public:
    explicit Publisher(Bus& bus);
    ~Publisher();
    Publisher(const Publisher&) = delete;
    Publisher& operator=(const Publisher&) = delete;
    /// Throws percept::Error when `message` exceeds a message bound or DDS refuses it.
    void Publish(const T& message);
    /// The subscribers matched so far.
    int Matched() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

template <typename T>
class Subscriber {
public:
    explicit Subscriber(Bus& bus);
    ~Subscriber();
    Subscriber(const Subscriber&) = delete;
    Subscriber& operator=(const Subscriber&) = delete;
    /// Up to `max` samples received since the last call, decoded and checked, oldest first.
    std::vector<T> Take(std::size_t max = 64);
    /// Waits up to `timeout` for data; true when some is there.
    bool Wait(std::chrono::milliseconds timeout);
    /// Samples dropped because they failed the checks, and the reason of the last one.
    std::size_t rejected() const { return rejected_; }
    const std::string& last_rejection() const { return last_rejection_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::size_t rejected_ = 0;
    std::string last_rejection_;
};

}  // namespace percept::net
