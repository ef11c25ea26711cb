// Prints the tracks percept master streams as JSON over UDP (percept master --udp HOST:PORT),
// docs/network.md gives the layout. Only POSIX sockets and nlohmann/json: a client needs
// nothing of percept.
//   percept-udp-listener [PORT [COUNT]]   (default 21234; COUNT: stop after so many packets)
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
    const int port = argc > 1 ? std::atoi(argv[1]) : 21234;
    const long count = argc > 2 ? std::atol(argv[2]) : 0;
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        std::perror("percept-udp-listener: bind");
        return 1;
    }
    std::string buffer(65536, '\0');
    for (long seen = 0; count == 0 || seen < count; ++seen) {
        const ssize_t n = ::recv(fd, buffer.data(), buffer.size(), 0);
        if (n <= 0) continue;
        const auto packet = nlohmann::json::parse(buffer.begin(), buffer.begin() + n, nullptr, false);
        if (packet.is_discarded() || !packet.contains("header")) {
            std::fprintf(stderr, "not a percept packet (%zd bytes)\n", n);
            continue;
        }
        const double stamp = packet["header"]["stamp"]["sec"].get<double>() + packet["header"]["stamp"]["nsec"].get<double>() * 1e-9;
        for (const auto& t : packet.value("people_tracks", nlohmann::json::array()))
            std::printf("%.3f person %lld at (%.2f, %.2f) height %.2f\n", stamp, t["id"].get<long long>(), t["x"].get<double>(),
                        t["y"].get<double>(), t["height"].get<double>());
        for (const auto& t : packet.value("pose_tracks", nlohmann::json::array())) {
            const auto& joints = t["joints"];
            std::printf("%.3f skeleton %lld %s %zu joints", stamp, t["id"].get<long long>(), t.value("face_name", "").c_str(), joints.size());
            if (joints.contains("HEAD"))
                std::printf(", head (%.2f, %.2f, %.2f)", joints["HEAD"]["x"].get<double>(), joints["HEAD"]["y"].get<double>(),
                            joints["HEAD"]["z"].get<double>());
            std::printf("\n");
        }
        std::fflush(stdout);
    }
    ::close(fd);
    return 0;
}
