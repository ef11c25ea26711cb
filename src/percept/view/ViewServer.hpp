#pragma once
/// The live viewer's server (docs/viewer.md): HTTP for the page's files and a WebSocket
/// (/ws) that sends every connected page the scene once and then the newest state, on
/// CivetWeb. Nothing it serves writes anything: the files are read into memory at start and
/// served by GET only, and the only messages a page may send are the replay's play / pause /
/// seek commands.
///
/// Each page has its own sender thread and a mailbox of one message: a page that reads slower
/// than states come gets only the newest (never a queue), and one whose socket takes no data
/// for `send_timeout_s` is dropped. A client message that is not a short JSON command (binary,
/// oversized, malformed) closes that client.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace percept::view {

struct ViewServerOptions {
    /// Where to listen: "127.0.0.1:8090" (this machine only, the default), "0.0.0.0:8090"
    /// (every interface), or port 0 for any free port (see ViewServer::port).
    std::string listen = "127.0.0.1:8090";
    /// The page's folder (index.html, its modules; three.js under node_modules/three, fetched
    /// by scripts/fetch-web.sh). Empty: the first of WebRootSearchPath() that has index.html.
    std::filesystem::path web_root;
    std::size_t max_clients = 128;          ///< more pages are refused
    std::size_t max_client_message = 1024;  ///< bytes; a longer message closes its client
    double send_timeout_s = 2.0;            ///< a page whose socket takes nothing this long is dropped

    /// Throws percept::Error naming the problem (malformed address, zero limits).
    void Validate() const;
};

/// Candidate page folders: $PERCEPT_WEB_DIR, <prefix>/share/percept/web, <source tree>/web.
std::vector<std::filesystem::path> WebRootSearchPath();

/// The page folder a server would use: the first candidate with index.html (empty when none),
/// and whether three.js is fetched there.
struct WebRootStatus {
    std::filesystem::path folder;
    bool three = false;
};
WebRootStatus FindWebRoot();

struct ViewServerStats {
    std::size_t clients = 0;            ///< pages connected now
    std::size_t connected = 0;          ///< pages that connected, in all
    std::size_t refused = 0;            ///< over max_clients
    std::size_t dropped_slow = 0;       ///< dropped: their socket took nothing for send_timeout_s
    std::size_t dropped_bad = 0;        ///< closed: they sent a binary, oversized or malformed message
    std::size_t commands = 0;           ///< replay commands taken
    std::uint64_t states = 0;           ///< states published
    std::uint64_t sent = 0;             ///< messages written to pages
    std::uint64_t skipped = 0;          ///< states a page did not get because a newer one came first
    std::uint64_t http_requests = 0;
};

/// A replay command from a page: "play", "pause" or "seek" (value: seconds from the start) or
/// "speed" (value: the playback rate).
using CommandFn = std::function<void(const std::string& command, double value)>;

class ViewServer {
public:
    /// Loads the page's files and starts listening. Throws percept::Error when the page folder
    /// or three.js is missing, or the address cannot be bound (naming it).
    explicit ViewServer(ViewServerOptions options, CommandFn on_command = {});
    ~ViewServer();
    ViewServer(const ViewServer&) = delete;
    ViewServer& operator=(const ViewServer&) = delete;

    /// The port listened on (the one chosen when asked for 0).
    int port() const;
    /// "http://127.0.0.1:8090/"; with 0.0.0.0, this machine's name.
    std::string url() const;

    /// The scene, sent to every page now and first to each page that connects.
    void SetScene(std::string json);
    /// The newest state: every page gets it, or a newer one. Never blocks on a page.
    void Publish(std::string json);

    ViewServerStats stats() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::view
