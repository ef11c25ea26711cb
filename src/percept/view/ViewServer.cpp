#include "percept/view/ViewServer.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"
#include "percept/core/Log.hpp"

#include <civetweb.h>
#include <dlfcn.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

// Debian's civetweb is built with USE_STACK_SIZE=102400: its threads get 100 KB stacks, and
// glibc puts the process's static TLS (64 KB in percept: glog, metis, CUDA, DDS, ...) at the top
// of each, which leaves civetweb's 16 KB request frames too little (a request crashed the
// master). percept's executable therefore gives every thread that asks for a stack size at
// least 1 MB; a larger request is kept as it is.
extern "C" int pthread_attr_setstacksize(pthread_attr_t* attr, size_t size) {
    using Fn = int (*)(pthread_attr_t*, size_t);
    static const Fn real = reinterpret_cast<Fn>(::dlsym(RTLD_NEXT, "pthread_attr_setstacksize"));
    constexpr size_t kMinimum = size_t{1} << 20;
    return real ? real(attr, size < kMinimum ? kMinimum : size) : EINVAL;
}

namespace percept::view {

namespace fs = std::filesystem;

namespace {

struct Address {
    std::string host;
    int port = 0;
};

// "HOST:PORT" with an IPv4 host (or localhost), or a bare port (this machine only).
Address ParseListen(const std::string& text) {
    static const std::regex full(R"(^(localhost|\d{1,3}\.\d{1,3}\.\d{1,3}\.\d{1,3}):(\d{1,5})$)");
    static const std::regex bare(R"(^(\d{1,5})$)");
    std::smatch m;
    Address a;
    if (text.size() <= 32 && std::regex_match(text, m, full)) {
        a.host = m[1] == "localhost" ? "127.0.0.1" : m[1].str();
        a.port = std::stoi(m[2]);
        std::istringstream in(a.host);
        for (std::string part; std::getline(in, part, '.');)
            if (std::stoi(part) > 255) PERCEPT_THROW("listen address '{}': {} is not an IPv4 address", text, a.host);
    } else if (text.size() <= 5 && std::regex_match(text, m, bare)) {
        a.host = "127.0.0.1";
        a.port = std::stoi(m[1]);
    } else {
        PERCEPT_THROW("listen address '{}' is not HOST:PORT (e.g. 127.0.0.1:8090, 0.0.0.0:8090) or a port", text);
    }
    if (a.port > 65535) PERCEPT_THROW("listen address '{}': port {} is over 65535", text, a.port);
    return a;
}

const char* MimeType(const fs::path& p) {
    const std::string e = p.extension().string();
    if (e == ".html") return "text/html; charset=utf-8";
    if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
    if (e == ".css") return "text/css; charset=utf-8";
    if (e == ".json") return "application/json";
    if (e == ".png") return "image/png";
    if (e == ".svg") return "image/svg+xml";
    if (e == ".ico") return "image/x-icon";
    return "application/octet-stream";
}

std::string ReadFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) PERCEPT_THROW("viewer: cannot read {}", p.string());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

void ViewServerOptions::Validate() const {
    (void)ParseListen(listen);
    if (max_clients == 0 || max_clients > 1000) PERCEPT_THROW("viewer: max_clients must be 1..1000, not {}", max_clients);
    if (max_client_message == 0) PERCEPT_THROW("viewer: max_client_message must be > 0");
    if (!(send_timeout_s > 0 && send_timeout_s <= 60)) PERCEPT_THROW("viewer: send_timeout_s must be in (0, 60], not {}", send_timeout_s);
}

std::vector<fs::path> WebRootSearchPath() { return FileSearchPath("PERCEPT_WEB_DIR", "web", "web"); }

WebRootStatus FindWebRoot() {
    WebRootStatus s;
    for (const fs::path& p : WebRootSearchPath())
        if (fs::is_regular_file(p / "index.html")) {
            s.folder = p;
            s.three = fs::is_regular_file(p / "node_modules/three/build/three.module.js");
            break;
        }
    return s;
}

struct ViewServer::Impl {
    struct File {
        std::string body;
        const char* mime;
    };
    struct Client {
        mg_connection* conn = nullptr;
        std::mutex mutex;
        std::condition_variable wake;
        std::shared_ptr<const std::string> scene, state;
        bool closing = false;
        std::thread writer;
    };

    ViewServerOptions options;
    CommandFn on_command;
    std::map<std::string, File> files;
    mg_context* ctx = nullptr;
    int port = 0;
    std::string host;

    mutable std::mutex mutex;  // clients, scene, stats
    std::map<const mg_connection*, std::unique_ptr<Client>> clients;
    std::shared_ptr<const std::string> scene, last_state;
    ViewServerStats stats;

    void Load(const fs::path& root) {
        std::size_t total = 0;
        auto add = [&](const std::string& url, const fs::path& p) {
            File f{ReadFile(p), MimeType(p)};
            total += f.body.size();
            if (total > (64u << 20)) PERCEPT_THROW("viewer: the page's files in {} are over 64 MB", root.string());
            files[url] = std::move(f);
        };
        for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
            const fs::path rel = fs::relative(it->path(), root);
            const std::string first = rel.begin()->string();
            if (it->is_directory() && (first == "node_modules" || first == "tests" || first.starts_with("."))) {
                it.disable_recursion_pending();
                continue;
            }
            if (!it->is_regular_file() || first.starts_with(".") || rel.filename() == "package.json" ||
                rel.filename() == "package-lock.json")
                continue;
            add("/" + rel.generic_string(), it->path());
        }
        if (!files.count("/index.html")) PERCEPT_THROW("viewer: {} has no index.html", root.string());
        files["/"] = files["/index.html"];
        // three.js, fetched by scripts/fetch-web.sh at the version web/package-lock.json pins.
        const fs::path three = root / "node_modules" / "three";
        for (const auto& [url, rel] : {std::pair{"/vendor/three.module.js", "build/three.module.js"},
                                       std::pair{"/vendor/OrbitControls.js", "examples/jsm/controls/OrbitControls.js"}}) {
            if (!fs::is_regular_file(three / rel))
                PERCEPT_THROW("viewer: three.js is not fetched ({} is missing): run scripts/fetch-web.sh", (three / rel).string());
            add(url, three / rel);
        }
        // OrbitControls imports the bare name 'three', which only an inline import map could
        // resolve (and the page's CSP allows no inline script): it is pointed at the file itself.
        std::string& orbit = files["/vendor/OrbitControls.js"].body;
        for (std::size_t at; (at = orbit.find("from 'three'")) != std::string::npos;) orbit.replace(at, 12, "from './three.module.js'");
    }

    // ---- HTTP
    static int OnRequest(mg_connection* conn, void* self) { return static_cast<Impl*>(self)->Serve(conn); }
    int Serve(mg_connection* conn) {
        const mg_request_info* ri = mg_get_request_info(conn);
        {
            std::lock_guard lock(mutex);
            ++stats.http_requests;
        }
        const std::string method = ri->request_method ? ri->request_method : "";
        if (method != "GET" && method != "HEAD") {
            mg_response_header_start(conn, 405);
            mg_response_header_add(conn, "Allow", "GET, HEAD", -1);
            mg_response_header_add(conn, "Content-Length", "0", -1);
            mg_response_header_send(conn);
            return 405;
        }
        const std::string uri = ri->local_uri ? ri->local_uri : "/";
        const auto f = files.find(uri);
        if (f == files.end()) {
            mg_send_http_error(conn, 404, "%s", "not found");
            return 404;
        }
        mg_response_header_start(conn, 200);
        mg_response_header_add(conn, "Content-Type", f->second.mime, -1);
        mg_response_header_add(conn, "Content-Length", std::to_string(f->second.body.size()).c_str(), -1);
        mg_response_header_add(conn, "Cache-Control", "no-cache", -1);
        mg_response_header_add(conn, "X-Content-Type-Options", "nosniff", -1);
        mg_response_header_add(conn, "Content-Security-Policy",
                               "default-src 'self'; connect-src 'self' ws: wss:; style-src 'self' 'unsafe-inline'; "
                               "img-src 'self' data:",
                               -1);
        mg_response_header_send(conn);
        if (method == "GET") mg_write(conn, f->second.body.data(), f->second.body.size());
        return 200;
    }

    // ---- WebSocket
    static int OnConnect(const mg_connection*, void* self) {
        auto* s = static_cast<Impl*>(self);
        std::lock_guard lock(s->mutex);
        if (s->clients.size() >= s->options.max_clients) {
            ++s->stats.refused;
            log::WarnLimited("view-refused", 10.0, "viewer: a page is refused: {} pages are connected already",
                             s->clients.size());
            return 1;
        }
        return 0;
    }
    static void OnReady(mg_connection* conn, void* self) { static_cast<Impl*>(self)->Ready(conn); }
    void Ready(mg_connection* conn) {
        auto c = std::make_unique<Client>();
        c->conn = conn;
        Client* raw = c.get();
        {
            std::lock_guard lock(mutex);
            c->scene = scene;
            c->state = last_state;  // a paused replay's page shows where it is
            ++stats.connected;
            clients[conn] = std::move(c);
            stats.clients = clients.size();
        }
        raw->writer = std::thread([this, raw] { Write(*raw); });
    }
    void Write(Client& c) {
        for (;;) {
            std::shared_ptr<const std::string> msg;
            {
                std::unique_lock lock(c.mutex);
                c.wake.wait(lock, [&] { return c.closing || c.scene || c.state; });
                if (c.closing) return;
                auto& slot = c.scene ? c.scene : c.state;
                msg = std::move(slot);
                slot.reset();
            }
            const int rc = mg_websocket_write(c.conn, MG_WEBSOCKET_OPCODE_TEXT, msg->data(), msg->size());
            std::lock_guard lock(mutex);
            // civetweb gives up on a socket that takes nothing for request_timeout_ms and returns
            // what it wrote: less than the message is a page that stopped reading.
            if (rc < static_cast<long long>(msg->size())) {
                // The socket took nothing for send_timeout_s (civetweb's request_timeout_ms), or
                // it is closing: this page gets nothing more; civetweb closes it.
                if (!c.closing) {
                    ++stats.dropped_slow;
                    log::WarnLimited("view-slow", 10.0, "viewer: a page that took no data for {:.1f} s is dropped",
                                     options.send_timeout_s);
                }
                return;
            }
            ++stats.sent;
        }
    }
    static int OnData(mg_connection* conn, int bits, char* data, size_t len, void* self) {
        return static_cast<Impl*>(self)->Data(conn, bits, data, len);
    }
    int Data(mg_connection*, int bits, char* data, size_t len) {
        const int opcode = bits & 0x0f;
        if (opcode == MG_WEBSOCKET_OPCODE_PING || opcode == MG_WEBSOCKET_OPCODE_PONG) return 1;
        if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
        auto bad = [&](const std::string& why) {
            std::lock_guard lock(mutex);
            ++stats.dropped_bad;
            log::WarnLimited("view-bad", 10.0, "viewer: a page is closed: {}", why);
            return 0;
        };
        if (opcode != MG_WEBSOCKET_OPCODE_TEXT || !(bits & 0x80)) return bad("it sent a binary or fragmented message");
        if (len > options.max_client_message) return bad(fmt::format("it sent {} bytes (at most {})", len, options.max_client_message));
        const auto j = nlohmann::json::parse(data, data + len, nullptr, false);
        if (j.is_discarded() || !j.is_object() || !j.contains("cmd") || !j["cmd"].is_string())
            return bad("it sent a message that is not a JSON command");
        const std::string cmd = j["cmd"].get<std::string>();
        double value = 0;
        if (j.contains("value")) {
            if (!j["value"].is_number() || !std::isfinite(j["value"].get<double>())) return bad("a command's value is not a number");
            value = j["value"].get<double>();
        }
        if (cmd != "play" && cmd != "pause" && cmd != "seek" && cmd != "speed") return bad("unknown command '" + cmd + "'");
        {
            std::lock_guard lock(mutex);
            ++stats.commands;
        }
        if (on_command) on_command(cmd, value);
        return 1;
    }
    static void OnClose(const mg_connection* conn, void* self) { static_cast<Impl*>(self)->Close(conn); }
    void Close(const mg_connection* conn) {
        std::unique_ptr<Client> c;
        {
            std::lock_guard lock(mutex);
            const auto it = clients.find(conn);
            if (it == clients.end()) return;
            c = std::move(it->second);
            clients.erase(it);
            stats.clients = clients.size();
        }
        Stop(*c);
    }
    static void Stop(Client& c) {
        {
            std::lock_guard lock(c.mutex);
            c.closing = true;
        }
        c.wake.notify_all();
        if (c.writer.joinable()) c.writer.join();
    }

    void Offer(const std::shared_ptr<const std::string>& msg, bool is_scene) {
        std::lock_guard lock(mutex);
        for (auto& [conn, c] : clients) {
            {
                std::lock_guard cl(c->mutex);
                auto& slot = is_scene ? c->scene : c->state;
                if (!is_scene && slot) ++stats.skipped;
                slot = msg;
            }
            c->wake.notify_one();
        }
    }

    // civetweb listens from mg_start2 on, before the handlers are set: a request in between
    // (a page reloading, a test polling) would meet civetweb without a document root.
    std::atomic<bool> ready{false};
    static int OnBegin(mg_connection* conn) {
        const auto* self = static_cast<Impl*>(mg_get_user_data(mg_get_context(conn)));
        if (self && self->ready) return 0;
        mg_send_http_error(conn, 503, "%s", "starting");
        return 503;
    }

    static int OnLog(const mg_connection*, const char* message) {
        log::WarnLimited("view-civetweb", 10.0, "viewer: {}", message);
        return 1;
    }
};

ViewServer::ViewServer(ViewServerOptions options, CommandFn on_command) : impl_(std::make_unique<Impl>()) {
    options.Validate();
    Impl& s = *impl_;
    s.options = options;
    s.on_command = std::move(on_command);
    fs::path root = options.web_root;
    if (root.empty()) {
        root = FindWebRoot().folder;
        if (root.empty()) PERCEPT_THROW("viewer: no page folder with index.html (set PERCEPT_WEB_DIR)");
    }
    if (!fs::is_directory(root)) PERCEPT_THROW("viewer: {} is not a folder", root.string());
    s.Load(root);

    static std::once_flag init;
    std::call_once(init, [] { mg_init_library(0); });
    const Address a = ParseListen(options.listen);
    s.host = a.host;
    const std::string ports = fmt::format("{}:{}", a.host, a.port);
    // One worker per open WebSocket (civetweb keeps it for the connection), and some for HTTP.
    const std::string threads = std::to_string(options.max_clients + 8);
    const std::string timeout = std::to_string(static_cast<long>(std::lround(options.send_timeout_s * 1000)));
    const char* config[] = {"listening_ports", ports.c_str(), "num_threads", threads.c_str(), "request_timeout_ms",
                            timeout.c_str(), "websocket_timeout_ms", "10000", "enable_websocket_ping_pong", "yes",
                            "enable_directory_listing", "no", nullptr};
    mg_callbacks callbacks{};
    callbacks.log_message = &Impl::OnLog;
    callbacks.begin_request = &Impl::OnBegin;
    mg_init_data init_data{&callbacks, &s, config};
    char error_text[256] = {0};
    unsigned error_code = 0;
    mg_error_data error{&error_code, error_text, sizeof(error_text)};
    s.ctx = mg_start2(&init_data, &error);
    if (!s.ctx) PERCEPT_THROW("viewer: cannot listen on {}: {}", ports, error_text[0] ? error_text : "civetweb failed to start");
    mg_set_websocket_handler(s.ctx, "/ws", &Impl::OnConnect, &Impl::OnReady, &Impl::OnData, &Impl::OnClose, &s);
    mg_set_request_handler(s.ctx, "/", &Impl::OnRequest, &s);
    s.ready = true;
    mg_server_port p[4];
    const int n = mg_get_server_ports(s.ctx, 4, p);
    s.port = n > 0 ? p[0].port : a.port;
}

ViewServer::~ViewServer() {
    Impl& s = *impl_;
    // Tell every sender to stop (a page closing now may be in Close() on a civetweb thread,
    // which joins its own sender: no one else joins it), then stop civetweb, which closes the
    // connections that are left and joins their senders in Close().
    {
        std::lock_guard lock(s.mutex);
        for (auto& [conn, c] : s.clients) {
            {
                std::lock_guard cl(c->mutex);
                c->closing = true;
            }
            c->wake.notify_all();
        }
    }
    if (s.ctx) mg_stop(s.ctx);
    // No civetweb thread is left: any sender still here is joined now.
    std::lock_guard lock(s.mutex);
    for (auto& [conn, c] : s.clients) Impl::Stop(*c);
    s.clients.clear();
}

int ViewServer::port() const { return impl_->port; }

std::string ViewServer::url() const {
    std::string host = impl_->host;
    if (host == "0.0.0.0") {
        char name[256] = {0};
        host = ::gethostname(name, sizeof(name) - 1) == 0 && name[0] ? name : "localhost";
    }
    return fmt::format("http://{}:{}/", host, impl_->port);
}

void ViewServer::SetScene(std::string json) {
    auto msg = std::make_shared<const std::string>(std::move(json));
    {
        std::lock_guard lock(impl_->mutex);
        impl_->scene = msg;
    }
    impl_->Offer(msg, true);
}

void ViewServer::Publish(std::string json) {
    auto msg = std::make_shared<const std::string>(std::move(json));
    {
        std::lock_guard lock(impl_->mutex);
        ++impl_->stats.states;
        impl_->last_state = msg;
    }
    impl_->Offer(msg, false);
}

ViewServerStats ViewServer::stats() const {
    std::lock_guard lock(impl_->mutex);
    return impl_->stats;
}

}  // namespace percept::view
