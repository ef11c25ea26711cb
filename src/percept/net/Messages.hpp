#pragma once
/// What travels between camera nodes, the master and clients besides NodeOutput (core): the
/// master's tracks at one stamp and a node's heartbeat. The wire format is IDL
/// (src/percept/net/idl/Percept.idl), compiled by Cyclone DDS's idlc at build time.

#include "percept/core/Camera.hpp"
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
    Stamp started_ns = 0;              ///< when the node started (its clock); a new value: a restart
    std::string calibration;           ///< CalibrationFingerprint of its cameras
};

/// The master's clock request (t0 on the master's clock), answered by every node.
struct ClockRequest {
    std::int64_t seq = 0;
    Stamp master_send_ns = 0;
};

/// A node's answer: t0 echoed, t1 and t2 on the node's clock (Cristian / NTP exchange).
struct ClockReply {
    std::string node;
    std::int64_t seq = 0;
    Stamp master_send_ns = 0, node_receive_ns = 0, node_send_ns = 0;
};

/// The master's network calibration (every camera with its intrinsics and pose), published
/// reliably and kept for late joiners; a node checks its own cameras against it.
struct NetworkCalibrationMessage {
    NetworkInfo network;
    Stamp stamp_ns = 0;
    std::string fingerprint;  ///< CalibrationFingerprint(network.cameras)
};

/// A 16-hex-digit fingerprint of the calibration of `cameras` (id, intrinsics, poses, depth
/// unit; order does not matter), equal on two machines exactly when they hold the same
/// calibration for those cameras (rotations to 1e-9, translations to a micrometre, intrinsics
/// to 1e-6).
std::string CalibrationFingerprint(const std::vector<CameraInfo>& cameras);

}  // namespace percept::net
