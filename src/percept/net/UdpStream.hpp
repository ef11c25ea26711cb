#pragma once
/// The tracks as JSON over UDP to a list of HOST:PORT targets, in OpenPTrack's message layout
/// (docs/network.md gives it field by field and where percept adds fields): one packet with the
/// people tracks ("people_tracks") and one with the skeleton tracks ("pose_tracks") per update;
/// an update too large for one datagram is split, each part a whole JSON object with the same
/// header. No images, nothing listens: it only sends.

#include "percept/core/Track.hpp"
#include "percept/net/Messages.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace percept::net {

struct UdpTarget {
    std::string host;
    int port = 0;
};

/// "HOST:PORT" or "[IPV6]:PORT"; throws percept::Error naming the target when malformed.
UdpTarget ParseUdpTarget(const std::string& text);

/// The JSON packets of one update (each at most `max_bytes`, unless one track alone is larger).
/// `seq` numbers the updates; stamps are the tracks' (the master's clock).
std::vector<std::string> OpenPTrackPackets(const TracksMessage& skeletons, const std::vector<Track>& people,
                                           std::uint64_t seq, std::size_t max_bytes = 60000);

class UdpStream {
public:
    /// Resolves every target; throws percept::Error naming the first that cannot be resolved.
    explicit UdpStream(const std::vector<UdpTarget>& targets);
    ~UdpStream();
    UdpStream(const UdpStream&) = delete;
    UdpStream& operator=(const UdpStream&) = delete;
    /// Sends one update to every target. A failed send is counted (and logged, rate-limited),
    /// never thrown: a client that is away must not stop the master.
    void Send(const TracksMessage& skeletons, const std::vector<Track>& people);
    std::size_t packets() const { return packets_; }
    std::size_t errors() const { return errors_; }
    std::size_t largest() const { return largest_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::uint64_t seq_ = 0;
    std::size_t packets_ = 0, errors_ = 0, largest_ = 0;
};

}  // namespace percept::net
