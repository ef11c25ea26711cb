#pragma once
// A minimal WebSocket client over a POSIX socket (RFC 6455), for the viewer's tests and its
// benchmark: it can also send what a browser never would (binary, oversized, fragmented or
// malformed frames) and stop reading (a slow client).

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <utility>

namespace percept::test {

class WsClient {
public:
    WsClient() = default;
    WsClient(const WsClient&) = delete;
    WsClient& operator=(const WsClient&) = delete;
    ~WsClient() { Close(); }

    /// Opens a TCP connection to 127.0.0.1:port (rcvbuf > 0: that small a receive buffer).
    bool Open(int port, int rcvbuf = 0) {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        if (fd_ < 0) return false;
        if (rcvbuf > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        return ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
    }
    /// Opens and upgrades to a WebSocket; true when the server answered 101.
    bool Connect(int port, int rcvbuf = 0, const std::string& path = "/ws") {
        if (!Open(port, rcvbuf)) return false;
        const std::string req = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
        if (!SendRaw(req)) return false;
        const std::string head = ReadHead(3000);
        status_ = head.size() > 12 ? std::atoi(head.c_str() + 9) : 0;
        return status_ == 101;
    }
    int status() const { return status_; }
    bool closed() const { return closed_; }

    /// One HTTP request (the whole text), the whole response back (until the server closes or
    /// Content-Length is read).
    std::string Http(const std::string& request, int timeout_ms = 3000) {
        if (!SendRaw(request)) return {};
        std::string head = ReadHead(timeout_ms);
        const auto cl = head.find("Content-Length: ");
        std::size_t want = cl == std::string::npos ? 0 : std::stoul(head.substr(cl + 16));
        std::string body = buffer_.substr(0, std::min(want, buffer_.size()));
        buffer_.erase(0, body.size());
        while (body.size() < want && Fill(timeout_ms)) {
            const std::size_t take = std::min(want - body.size(), buffer_.size());
            body += buffer_.substr(0, take);
            buffer_.erase(0, take);
        }
        return head + body;
    }

    bool SendRaw(const std::string& bytes) {
        std::size_t done = 0;
        while (done < bytes.size()) {
            const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
            if (n <= 0) return false;
            done += static_cast<std::size_t>(n);
        }
        return true;
    }
    /// A masked client frame.
    bool SendFrame(std::uint8_t opcode, const std::string& payload, bool fin = true) {
        std::string f;
        f.push_back(static_cast<char>((fin ? 0x80 : 0) | opcode));
        const std::size_t n = payload.size();
        if (n < 126) {
            f.push_back(static_cast<char>(0x80 | n));
        } else if (n < 65536) {
            f.push_back(static_cast<char>(0x80 | 126));
            f.push_back(static_cast<char>(n >> 8));
            f.push_back(static_cast<char>(n & 0xff));
        } else {
            f.push_back(static_cast<char>(0x80 | 127));
            for (int i = 7; i >= 0; --i) f.push_back(static_cast<char>((static_cast<std::uint64_t>(n) >> (8 * i)) & 0xff));
        }
        const char mask[4] = {0x12, 0x34, 0x56, 0x78};
        f.append(mask, 4);
        for (std::size_t i = 0; i < n; ++i) f.push_back(static_cast<char>(payload[i] ^ mask[i % 4]));
        return SendRaw(f);
    }
    bool SendText(const std::string& text) { return SendFrame(0x1, text); }

    /// The next text message, or nullopt on timeout or when the server closed.
    std::optional<std::string> Receive(int timeout_ms) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
        for (;;) {
            if (auto m = Parse()) {
                if (m->first == 0x8) {
                    closed_ = true;
                    return std::nullopt;
                }
                if (m->first == 0x9) {
                    SendFrame(0xA, m->second);
                    continue;
                }
                if (m->first == 0x1) return m->second;
                continue;
            }
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()).count();
            if (left <= 0 || !Fill(static_cast<int>(left))) return std::nullopt;
        }
    }

    void Close() {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

private:
    // Reads into buffer_; false on timeout or when the peer closed (then closed_).
    bool Fill(int timeout_ms) {
        if (fd_ < 0) return false;
        pollfd p{fd_, POLLIN, 0};
        if (::poll(&p, 1, timeout_ms) <= 0) return false;
        char buf[65536];
        const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
        if (n <= 0) {
            closed_ = true;
            return false;
        }
        buffer_.append(buf, static_cast<std::size_t>(n));
        return true;
    }
    std::string ReadHead(int timeout_ms) {
        std::size_t end;
        while ((end = buffer_.find("\r\n\r\n")) == std::string::npos)
            if (!Fill(timeout_ms)) return std::exchange(buffer_, {});
        std::string head = buffer_.substr(0, end + 4);
        buffer_.erase(0, end + 4);
        return head;
    }
    // One whole (unmasked, server) frame from buffer_: opcode and payload.
    std::optional<std::pair<int, std::string>> Parse() {
        if (buffer_.size() < 2) return std::nullopt;
        const auto b = [&](std::size_t i) { return static_cast<std::uint8_t>(buffer_[i]); };
        const int opcode = b(0) & 0x0f;
        std::uint64_t n = b(1) & 0x7f;
        std::size_t at = 2;
        if (n == 126) {
            if (buffer_.size() < 4) return std::nullopt;
            n = (static_cast<std::uint64_t>(b(2)) << 8) | b(3);
            at = 4;
        } else if (n == 127) {
            if (buffer_.size() < 10) return std::nullopt;
            n = 0;
            for (int i = 0; i < 8; ++i) n = (n << 8) | b(2 + static_cast<std::size_t>(i));
            at = 10;
        }
        if (buffer_.size() < at + n) return std::nullopt;
        std::string payload = buffer_.substr(at, n);
        buffer_.erase(0, at + n);
        return std::pair{opcode, std::move(payload)};
    }

    int fd_ = -1;
    int status_ = 0;
    bool closed_ = false;
    std::string buffer_;
};

}  // namespace percept::test
