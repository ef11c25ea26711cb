#include "percept/net/UdpStream.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/JointModel.hpp"
#include "percept/core/Log.hpp"

#include <nlohmann/json.hpp>

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace percept::net {
namespace {

using nlohmann::json;

// OpenPTrack's joint names: its HEAD is percept's nose; the other names upper-cased.
std::string JointKey(int j) {
    if (j == Index(Joint::kNose)) return "HEAD";
    std::string name(JointName(static_cast<Joint>(j)));
    for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return name;
}

json Header(std::uint64_t seq, Stamp stamp_ns) {
    return {{"seq", seq},
            {"stamp", {{"sec", stamp_ns / 1'000'000'000}, {"nsec", stamp_ns % 1'000'000'000}}},
            {"frame_id", "world"}};
}

json Common(const Track& t, Stamp now_ns) {
    json j = {{"id", t.id}, {"x", t.position.x()}, {"y", t.position.y()}, {"height", t.height_m},
              {"age", t.AgeSeconds(now_ns)}, {"confidence", t.confidence}};
    // Where percept adds fields: velocity, fallen; stable_id and face_name as OpenPTrack's
    // face recognition sends them, only when known.
    j["velocity"] = {t.velocity.x(), t.velocity.y()};
    j["fallen"] = t.fallen;
    if (t.stable_id >= 0) j["stable_id"] = t.stable_id;
    if (!t.name.empty()) j["face_name"] = t.name;
    return j;
}

// Packs `items` into as few packets as fit max_bytes, each {"header":..., key: [...]}.
void Pack(const json& header, const char* key, std::vector<json>& items, std::size_t max_bytes, std::vector<std::string>& out) {
    json packet = {{"header", header}, {key, json::array()}};
    std::size_t size = packet.dump().size();
    bool any = false;
    for (json& item : items) {
        const std::size_t add = item.dump().size() + 1;
        if (any && size + add > max_bytes) {
            out.push_back(packet.dump());
            packet[key] = json::array();
            size = json({{"header", header}, {key, json::array()}}).dump().size();
        }
        size += add;
        packet[key].push_back(std::move(item));
        any = true;
    }
    out.push_back(packet.dump());
}

}  // namespace

UdpTarget ParseUdpTarget(const std::string& text) {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
        PERCEPT_THROW("UDP target '{}' is not HOST:PORT", text);
    UdpTarget t;
    t.host = text.substr(0, colon);
    if (t.host.size() > 2 && t.host.front() == '[' && t.host.back() == ']') t.host = t.host.substr(1, t.host.size() - 2);
    const std::string port = text.substr(colon + 1);
    if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) < 1 || std::stoi(port) > 65535)
        PERCEPT_THROW("UDP target '{}': the port is 1..65535", text);
    t.port = std::stoi(port);
    return t;
}

std::vector<std::string> OpenPTrackPackets(const TracksMessage& skeletons, const std::vector<Track>& people, std::uint64_t seq,
                                           std::size_t max_bytes) {
    const json header = Header(seq, skeletons.stamp_ns);
    std::vector<std::string> out;
    std::vector<json> items;
    for (const Track& t : people) items.push_back(Common(t, skeletons.stamp_ns));
    Pack(header, "people_tracks", items, max_bytes, out);
    items.clear();
    for (const Track& t : skeletons.tracks) {
        json j = Common(t, skeletons.stamp_ns);
        j["joints"] = json::object();
        if (t.skeleton) {
            for (int k = 0; k < kNumJoints; ++k) {
                const Joint3D& joint = t.skeleton->joints[static_cast<std::size_t>(k)];
                if (!joint.valid) continue;
                j["joints"][JointKey(k)] = {{"x", joint.position.x()}, {"y", joint.position.y()}, {"z", joint.position.z()},
                                           {"confidence", joint.confidence}};
            }
        }
        items.push_back(std::move(j));
    }
    Pack(header, "pose_tracks", items, max_bytes, out);
    return out;
}

struct UdpStream::Impl {
    struct Socket {
        int fd = -1;
        sockaddr_storage addr{};
        socklen_t len = 0;
        std::string name;
    };
    std::vector<Socket> sockets;
    ~Impl() {
        for (auto& s : sockets)
            if (s.fd >= 0) ::close(s.fd);
    }
};

UdpStream::UdpStream(const std::vector<UdpTarget>& targets) : impl_(std::make_unique<Impl>()) {
    for (const UdpTarget& t : targets) {
        addrinfo hints{};
        hints.ai_family = AF_UNSPEC;
        hints.ai_socktype = SOCK_DGRAM;
        addrinfo* found = nullptr;
        const int rc = ::getaddrinfo(t.host.c_str(), std::to_string(t.port).c_str(), &hints, &found);
        if (rc != 0 || found == nullptr) PERCEPT_THROW("UDP target {}:{}: {}", t.host, t.port, ::gai_strerror(rc));
        Impl::Socket s;
        s.fd = ::socket(found->ai_family, SOCK_DGRAM, 0);
        std::memcpy(&s.addr, found->ai_addr, found->ai_addrlen);
        s.len = found->ai_addrlen;
        ::freeaddrinfo(found);
        if (s.fd < 0) PERCEPT_THROW("UDP target {}:{}: cannot open a socket: {}", t.host, t.port, std::strerror(errno));
        s.name = t.host + ":" + std::to_string(t.port);
        impl_->sockets.push_back(s);
    }
}

UdpStream::~UdpStream() = default;

void UdpStream::Send(const TracksMessage& skeletons, const std::vector<Track>& people) {
    const auto packets = OpenPTrackPackets(skeletons, people, seq_++);
    for (const std::string& p : packets) {
        largest_ = std::max(largest_, p.size());
        for (const auto& s : impl_->sockets) {
            const ssize_t n = ::sendto(s.fd, p.data(), p.size(), 0, reinterpret_cast<const sockaddr*>(&s.addr), s.len);
            if (n != static_cast<ssize_t>(p.size())) {
                ++errors_;
                log::WarnLimited("udp-send", 5.0, "network: UDP to {} failed: {}", s.name, std::strerror(errno));
            } else {
                ++packets_;
            }
        }
    }
}

}  // namespace percept::net
