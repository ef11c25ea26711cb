// The live viewer's server: it serves the page and nothing else, sends every page the scene and
// the newest state, and closes or drops the pages that misbehave without slowing the others.
#include "WsClient.hpp"
#include "TestSupport.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/JointModel.hpp"
#include "percept/view/ViewServer.hpp"
#include "percept/view/ViewState.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <thread>

namespace percept::view {
namespace {

namespace fs = std::filesystem;
using test::WsClient;
using Clock = std::chrono::steady_clock;

// A page folder like web/: index.html, a module, and three.js where fetch-web.sh puts it.
struct WebRoot {
    test::TempDir dir;
    explicit WebRoot(bool with_three = true) {
        std::ofstream(dir.path() / "index.html") << "<!doctype html><title>percept viewer</title>";
        std::ofstream(dir.path() / "viewer.js") << "export const x = 1;";
        std::ofstream(dir.path() / "package.json") << "{}";
        if (with_three) {
            fs::create_directories(dir.path() / "node_modules/three/build");
            fs::create_directories(dir.path() / "node_modules/three/examples/jsm/controls");
            std::ofstream(dir.path() / "node_modules/three/build/three.module.js") << "export const REVISION = '170';";
            std::ofstream(dir.path() / "node_modules/three/examples/jsm/controls/OrbitControls.js") << "export class OrbitControls {}";
        }
    }
};

ViewServerOptions Options(const WebRoot& root) {
    ViewServerOptions o;
    o.listen = "127.0.0.1:0";
    o.web_root = root.dir.path();
    o.send_timeout_s = 0.5;
    return o;
}

std::string Get(int port, const std::string& method, const std::string& path) {
    WsClient c;
    if (!c.Open(port)) return {};
    return c.Http(method + " " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Length: 0\r\n\r\n");
}
int Status(const std::string& response) { return response.size() > 12 ? std::atoi(response.c_str() + 9) : 0; }

template <typename F>
bool Eventually(F ok, double seconds = 3.0) {
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < until) {
        if (ok()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return ok();
}

TEST(ViewServer, ServesThePageAndNothingElse) {
    WebRoot root;
    ViewServer s(Options(root));
    ASSERT_GT(s.port(), 0);
    EXPECT_EQ(s.url(), "http://127.0.0.1:" + std::to_string(s.port()) + "/");
    const std::string index = Get(s.port(), "GET", "/");
    EXPECT_EQ(Status(index), 200);
    EXPECT_NE(index.find("text/html"), std::string::npos);
    EXPECT_NE(index.find("<title>percept viewer</title>"), std::string::npos);
    EXPECT_NE(index.find("X-Content-Type-Options: nosniff"), std::string::npos);
    EXPECT_EQ(Status(Get(s.port(), "GET", "/viewer.js")), 200);
    EXPECT_EQ(Status(Get(s.port(), "GET", "/vendor/three.module.js")), 200);
    EXPECT_EQ(Status(Get(s.port(), "HEAD", "/index.html")), 200);
    // Not served: what is not a page file, and anything outside the folder.
    for (const char* path : {"/package.json", "/node_modules/three/build/three.module.js", "/../../../etc/passwd",
                             "/%2e%2e/%2e%2e/etc/passwd", "/nothing.html", "/ws"})
        EXPECT_EQ(Status(Get(s.port(), "GET", path)), 404) << path;
    // No endpoint writes anything.
    for (const char* method : {"POST", "PUT", "DELETE", "PATCH"}) EXPECT_EQ(Status(Get(s.port(), method, "/index.html")), 405) << method;
    EXPECT_FALSE(fs::exists(root.dir.path() / "x"));
}

TEST(ViewServer, MissingFilesAndBadAddressesAreClearErrors) {
    WebRoot no_three(false);
    try {
        ViewServer s(Options(no_three));
        FAIL() << "started without three.js";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("scripts/fetch-web.sh"), std::string::npos) << e.what();
    }
    WebRoot root;
    for (const char* bad : {"", "abc", "127.0.0.1", "1.2.3.4:99999", "300.1.1.1:80", "127.0.0.1:-1", "::1:80", "host name:80"}) {
        ViewServerOptions o = Options(root);
        o.listen = bad;
        EXPECT_THROW(ViewServer{o}, Error) << bad;
    }
    // An address in use names it.
    ViewServer first(Options(root));
    ViewServerOptions again = Options(root);
    again.listen = "127.0.0.1:" + std::to_string(first.port());
    try {
        ViewServer second(again);
        FAIL() << "two servers on one port";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(std::to_string(first.port())), std::string::npos) << e.what();
    }
}

TEST(ViewServer, APageGetsTheSceneThenTheNewestState) {
    WebRoot root;
    ViewServer s(Options(root));
    SceneInfo scene;
    scene.title = "test";
    CameraInfo cam;
    cam.id = "cam0";
    cam.depth = Intrinsics(512, 424, 365, 365, 256, 212);
    scene.network.cameras.push_back(cam);
    s.SetScene(SceneJson(scene));
    s.Publish(StateJson(1, 0.0, {}, {}, {}));
    WsClient c;
    ASSERT_TRUE(c.Connect(s.port()));
    const auto first = c.Receive(2000);
    ASSERT_TRUE(first);
    const auto j = nlohmann::json::parse(*first);
    EXPECT_EQ(j["type"], "scene");
    EXPECT_EQ(j["cameras"][0]["id"], "cam0");
    EXPECT_EQ(j["joints"].size(), static_cast<std::size_t>(kNumJoints));
    const auto second = c.Receive(2000);  // the state published before it connected
    ASSERT_TRUE(second);
    EXPECT_EQ(nlohmann::json::parse(*second)["stamp_ns"], 1);

    Track t;
    t.id = 7;
    t.position = {1, 2, 0};
    t.fallen = true;
    Skeleton3D sk;
    sk.joints[0].position = {1, 2, 0.3};
    sk.joints[0].valid = true;
    sk.joints[1].position = {std::nan(""), 0, 0};  // never NaN on the wire
    sk.joints[1].valid = true;
    t.skeleton = sk;
    NodeRow n;
    n.name = "node-cam0";
    n.stale = true;
    for (Stamp k = 2; k <= 50; ++k) s.Publish(StateJson(k, 0.1, {t}, {}, {n}));
    Stamp last = 0;
    nlohmann::json newest;
    while (last < 50) {
        const auto m = c.Receive(2000);
        ASSERT_TRUE(m) << "the newest state never came (last " << last << ")";
        newest = nlohmann::json::parse(*m);
        ASSERT_GT(newest["stamp_ns"].get<Stamp>(), last) << "states out of order";
        last = newest["stamp_ns"].get<Stamp>();
    }
    EXPECT_EQ(newest["tracks"][0]["id"], 7);
    EXPECT_TRUE(newest["tracks"][0]["fallen"].get<bool>());
    EXPECT_TRUE(newest["tracks"][0]["joints"][1].is_null());
    EXPECT_TRUE(newest["nodes"][0]["stale"].get<bool>());
    EXPECT_EQ(s.stats().clients, 1u);
}

TEST(ViewServer, MalformedOrOversizedMessagesCloseTheirPageOnly) {
    WebRoot root;
    std::atomic<int> commands{0};
    double seek_to = -1;
    ViewServer s(Options(root), [&](const std::string& cmd, double v) {
        if (cmd == "seek") seek_to = v;
        ++commands;
    });
    s.SetScene(SceneJson({}));
    WsClient good;
    ASSERT_TRUE(good.Connect(s.port()));
    ASSERT_TRUE(good.Receive(2000));
    struct Bad {
        const char* what;
        std::uint8_t opcode;
        std::string payload;
        bool fin = true;
    };
    const std::vector<Bad> bad = {{"binary", 0x2, "abc"},
                                  {"oversized", 0x1, "{\"cmd\":\"play\",\"pad\":\"" + std::string(4000, 'x') + "\"}"},
                                  {"not JSON", 0x1, "hello"},
                                  {"not an object", 0x1, "[1,2]"},
                                  {"unknown command", 0x1, R"({"cmd":"delete","value":1})"},
                                  {"value not a number", 0x1, R"({"cmd":"seek","value":"x"})"},
                                  {"fragmented", 0x1, R"({"cmd":"pl)", false}};
    for (const Bad& b : bad) {
        WsClient c;
        ASSERT_TRUE(c.Connect(s.port())) << b.what;
        ASSERT_TRUE(c.Receive(2000)) << b.what;
        ASSERT_TRUE(c.SendFrame(b.opcode, b.payload, b.fin)) << b.what;
        EXPECT_FALSE(c.Receive(3000)) << b.what;
        EXPECT_TRUE(c.closed()) << b.what << ": the page was not closed";
    }
    EXPECT_EQ(s.stats().dropped_bad, bad.size());
    // A good command goes through; the good page still gets states.
    ASSERT_TRUE(good.SendText(R"({"cmd":"seek","value":3.5})"));
    EXPECT_TRUE(Eventually([&] { return commands.load() == 1; }));
    EXPECT_DOUBLE_EQ(seek_to, 3.5);
    s.Publish(StateJson(9, 0, {}, {}, {}));
    const auto m = good.Receive(2000);
    ASSERT_TRUE(m);
    EXPECT_EQ(nlohmann::json::parse(*m)["stamp_ns"], 9);
    EXPECT_TRUE(Eventually([&] { return s.stats().clients == 1; }));
}

TEST(ViewServer, ASlowPageIsDroppedAndNeverSlowsPublishing) {
    WebRoot root;
    ViewServer s(Options(root));  // send timeout 0.5 s
    s.SetScene(SceneJson({}));
    WsClient slow, fast;
    ASSERT_TRUE(slow.Connect(s.port(), 4096));  // reads nothing from here on
    ASSERT_TRUE(fast.Connect(s.port()));
    ASSERT_TRUE(fast.Receive(2000));
    std::atomic<bool> reading{true};
    std::atomic<Stamp> newest{0};
    std::thread reader([&] {
        while (reading) {
            if (const auto m = fast.Receive(100)) {
                const auto j = nlohmann::json::parse(*m, nullptr, false);
                if (!j.is_discarded() && j.contains("stamp_ns")) newest = j["stamp_ns"].get<Stamp>();
            }
        }
    });
    const std::string pad(1 << 20, 'x');  // 1 MB states: the slow page's socket fills at once
    double worst_ms = 0;
    for (Stamp k = 1; k <= 150; ++k) {
        const std::string state = R"({"type":"state","stamp_ns":)" + std::to_string(k) + R"(,"pad":")" + pad + "\"}";
        const auto t0 = Clock::now();
        s.Publish(state);
        worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_TRUE(Eventually([&] { return newest.load() == 150; })) << "the reading page got " << newest.load();
    EXPECT_TRUE(Eventually([&] { return s.stats().dropped_slow >= 1; })) << "the slow page was not dropped";
    reading = false;
    reader.join();
    EXPECT_LT(worst_ms, 50.0) << "Publish waited for a page";
    EXPECT_GT(s.stats().skipped, 0u) << "states were queued, not replaced";
}

TEST(ViewServer, PagesOverTheLimitAreRefused) {
    WebRoot root;
    ViewServerOptions o = Options(root);
    o.max_clients = 2;
    ViewServer s(o);
    WsClient a, b, c;
    ASSERT_TRUE(a.Connect(s.port()));
    ASSERT_TRUE(b.Connect(s.port()));
    ASSERT_TRUE(Eventually([&] { return s.stats().clients == 2; }));
    EXPECT_FALSE(c.Connect(s.port()));
    EXPECT_EQ(s.stats().refused, 1u);
    a.Close();
    ASSERT_TRUE(Eventually([&] { return s.stats().clients == 1; }));
    WsClient d;
    EXPECT_TRUE(d.Connect(s.port()));
}

// The occupancy map travels as one character per cell; a map over 1024 cells a side is reduced,
// each cell the most occupied of its block (a wall never disappears).
TEST(ViewState, TheMapTravelsAsCellsAndALargeOneIsReducedKeepingWalls) {
    OccupancyGrid small(3, 2, 0.05, {1, 2, 0.1});
    small.at(0, 0) = 100;
    small.at(1, 0) = 0;
    small.at(2, 1) = 49;
    MapCells m = EncodeMap(small);
    EXPECT_EQ(m.width, 3);
    EXPECT_EQ(m.height, 2);
    EXPECT_EQ(m.cells, "#.???.");
    SceneInfo scene;
    scene.map = small;
    const auto j = nlohmann::json::parse(SceneJson(scene));
    EXPECT_EQ(j["map"]["cells"], "#.???.");
    EXPECT_DOUBLE_EQ(j["map"]["origin"][2].get<double>(), 0.1);
    EXPECT_FALSE(nlohmann::json::parse(SceneJson({})).contains("map"));

    OccupancyGrid big(3000, 1000, 0.01, {0, 0, 0});
    for (int y = 0; y < 1000; ++y) big.at(1500, y) = 100;  // a one-cell wall
    for (int x = 0; x < 3000; ++x) big.at(x, 10) = 0;
    m = EncodeMap(big);
    EXPECT_EQ(m.width, 1000);  // reduced by 3
    EXPECT_EQ(m.height, 334);
    EXPECT_DOUBLE_EQ(m.resolution_m, 0.03);
    for (int y = 0; y < m.height; ++y) EXPECT_EQ(m.cells[static_cast<std::size_t>(y * m.width + 500)], '#') << y;
    EXPECT_EQ(m.cells[static_cast<std::size_t>(3 * m.width + 10)], '.');
    EXPECT_EQ(m.cells[static_cast<std::size_t>(100 * m.width + 10)], '?');
}

TEST(ViewServer, FiftyPagesAtOnceAllGetTheScene) {
    WebRoot root;
    ViewServer s(Options(root));
    s.SetScene(SceneJson({}));
    std::vector<std::unique_ptr<WsClient>> pages(50);
    std::vector<std::thread> threads;
    std::atomic<int> got{0};
    for (auto& p : pages) {
        p = std::make_unique<WsClient>();
        threads.emplace_back([&, c = p.get()] {
            if (c->Connect(s.port()) && c->Receive(5000)) ++got;
        });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(got.load(), 50);
    EXPECT_EQ(s.stats().clients, 50u);
}

}  // namespace
}  // namespace percept::view
