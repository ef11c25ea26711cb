#pragma once
/// What travels between camera nodes, the master and clients besides NodeOutput (core): the
/// master's tracks at one stamp and a node's heartbeat. The wire format is IDL
/// (src/percept/net/idl/Percept.idl), compiled by Cyclone DDS's idlc at build time.

#include "percept/core/Time.hpp"
#include "percept/core/Track.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace percept::net {

/// The master's tracks at one stamp, world frame.
struct TracksMessage {
    Stamp stamp_ns = 0;
    std::vector<Track> tracks;
};

/// A node's heartbeat.
struct NodeStatus {
    std::string node;                  ///< the node's name, [A-Za-z0-9_-]+
    std::vector<std::string> cameras;  ///< the cameras it runs
    Stamp stamp_ns = 0;                ///< the node's clock when sent
    double rate_hz = 0;                ///< frames processed per second, recently
    std::uint64_t frames = 0, dropped = 0;
    double latency_ms = 0;             ///< capture to publication, recently
    std::string message;               ///< empty, or what is wrong (e.g. "cam1: no frames for 5 s")
};

}  // namespace percept::net
