// percept master and percept node as separate processes over DDS on this machine: the same
// tracks as the one-process run of the same recording.
#include "RunPercept.hpp"
#include "TestSupport.hpp"

#include "percept/io/Calibration.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/TrackStream.hpp"

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

namespace percept {
namespace {

std::vector<std::string> Lines(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

std::vector<double> SortedX(const std::string& line) {
    std::vector<double> x;
    for (const Track& t : io::ParseTrackStreamLine(line).tracks) x.push_back(t.position.x());
    std::sort(x.begin(), x.end());
    return x;
}

// The skeleton tracks of a tracks.jsonl against the recording's ground truth, after the first
// second: mean joint error of the people matched (mean joint within 0.5 m) and the share of
// people matched.
struct Accuracy {
    double mpjpe_m = 0, recall = 0;
    std::size_t people = 0;
};

Accuracy Score(const std::filesystem::path& tracks, const std::filesystem::path& recording) {
    io::RecordingReader reader(recording);
    auto truth = reader.ReadGroundTruth();
    std::sort(truth.begin(), truth.end(), [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
    Accuracy acc;
    double error_sum = 0;
    std::size_t joints = 0, matched = 0;
    const auto lines = Lines(tracks);
    if (lines.empty() || truth.empty()) return acc;
    const Stamp from = truth.front().stamp_ns + 1'000'000'000;
    for (const auto& line : lines) {
        const auto r = io::ParseTrackStreamLine(line);
        if (r.stamp_ns < from) continue;
        auto it = std::lower_bound(truth.begin(), truth.end(), r.stamp_ns, [](const auto& f, Stamp t) { return f.stamp_ns < t; });
        if (it == truth.end() || std::llabs(it->stamp_ns - r.stamp_ns) > 20'000'000) continue;
        for (const PersonTruth& p : it->people) {
            const auto center = p.skeleton.MeanPosition();
            if (!center || p.skeleton.CountValid() < 8) continue;
            ++acc.people;
            const Track* best = nullptr;
            double best_d = 0.5;
            for (const Track& t : r.tracks) {
                const auto c = t.skeleton ? t.skeleton->MeanPosition() : std::nullopt;
                if (c && (*c - *center).norm() < best_d) best_d = (*c - *center).norm(), best = &t;
            }
            if (!best) continue;
            ++matched;
            for (int j = 0; j < kNumJoints; ++j) {
                if (p.skeleton.joints[j].valid && best->skeleton->joints[j].valid) {
                    error_sum += (p.skeleton.joints[j].position - best->skeleton->joints[j].position).norm();
                    ++joints;
                }
            }
        }
    }
    acc.mpjpe_m = joints ? error_sum / static_cast<double>(joints) : 1e9;
    acc.recall = acc.people ? static_cast<double>(matched) / static_cast<double>(acc.people) : 0;
    return acc;
}

nlohmann::json Metrics(const std::filesystem::path& dir) {
    std::ifstream in(dir / "metrics.json");
    return nlohmann::json::parse(in);
}

std::string Partition() {
    std::random_device rd;
    return " --partition test-" + std::to_string(rd()) + " ";
}

// " --start-at T ": 2 s from now, for nodes that are to play a recording together.
std::string StartAt() {
    const auto now = std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    return " --start-at " + std::to_string(now + 2) + " ";
}

// A master and one node per camera pair of `rec`, the nodes starting the recording together
// 2 s from now; extra flags for the master and for each node (by index).
int RunNetwork(const std::filesystem::path& dir, const std::string& out, const std::string& master_flags,
               const std::vector<std::string>& node_flags) {
    const std::string exe = PERCEPT_EXE, partition = Partition();
    const std::string at = StartAt();
    const std::vector<std::string> cameras = {"cam0,cam1", "cam2,cam3"};
    std::string cmd = "cd " + dir.string() + " && (" + exe + " master --network rec/network.yaml --estimator oracle --out " + out +
                      partition + master_flags + " 2>" + out + ".log & ";
    for (std::size_t i = 0; i < cameras.size(); ++i) {
        cmd += exe + " node --recording rec --estimator oracle --quiet --cameras " + cameras[i] + at + partition +
               (i < node_flags.size() ? node_flags[i] : "") + " & ";
    }
    cmd += "wait) >" + out + ".nodes.log 2>&1";
    return std::system(cmd.c_str());
}

TEST(NetworkCli, MasterAndTwoNodesGiveTheOneProcessTracks) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 4 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    r = test::RunPercept("run --recording rec --estimator oracle --out one --snapshots 0 --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(RunNetwork(dir.path(), "net", "", {}), 0) << test::ReadText(dir / "net.log");
    std::ifstream metrics_file(dir / "net/metrics.json");
    const auto metrics = nlohmann::json::parse(metrics_file);
    EXPECT_EQ(metrics["nodes"], 2);
    EXPECT_EQ(metrics["rejected"], 0);
    const auto one = Lines(dir / "one/tracks.jsonl"), net = Lines(dir / "net/tracks.jsonl");
    ASSERT_FALSE(one.empty());
    ASSERT_FALSE(net.empty());
    // The outputs arrive over loopback (best effort: the test allows 2 % lost under load), and
    // none after newer ones (the nodes start the recording together).
    std::size_t frames = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "rec")) {
        if (e.is_directory() && std::filesystem::exists(e.path() / "index.csv")) frames += Lines(e.path() / "index.csv").size() - 1;
    }
    EXPECT_GE(static_cast<double>(metrics["received"].get<std::size_t>()), 0.98 * static_cast<double>(frames))
        << test::ReadText(dir / "net.log");
    EXPECT_EQ(metrics["master"]["late"], 0) << metrics.dump(2);
    EXPECT_LE(metrics["received"].get<std::size_t>(), frames);
    EXPECT_NEAR(static_cast<double>(net.size()), static_cast<double>(one.size()), 0.1 * static_cast<double>(one.size()));
    // The same people at the end, within 5 cm.
    const auto a = SortedX(one.back()), b = SortedX(net.back());
    ASSERT_EQ(a.size(), b.size()) << one.back() << "\n" << net.back();
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 0.05);
}

// kill -9 of one node mid-run: the master reports it stale 3 s after its last heartbeat and
// goes on with the other node's cameras to the end.
TEST(NetworkCli, AKilledNodeIsReportedStaleAndTheOthersGoOn) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 8 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    std::random_device rd;
    const std::string partition = " --partition test-" + std::to_string(rd()) + " ";
    const std::string exe = PERCEPT_EXE;
    const std::string cmd = "cd " + dir.path().string() + " && (" + exe +
                            " master --network rec/network.yaml --estimator oracle --out net --duration 10" + partition +
                            "--quiet 2>master.log & " + exe + " node --recording rec --cameras cam0,cam1 --estimator oracle" +
                            partition + "--quiet & victim=$!; " + exe +
                            " node --recording rec --cameras cam2,cam3 --estimator oracle" + partition +
                            "--quiet & sleep 3; kill -9 $victim; wait) >net.log 2>&1";
    std::system(cmd.c_str());  // the killed node makes the shell's status non-zero
    const std::string log = test::ReadText(dir / "master.log");
    EXPECT_NE(log.find("node node-cam0 is stale: no heartbeat for 2."), std::string::npos) << log;
    std::ifstream metrics_file(dir / "net/metrics.json");
    const auto metrics = nlohmann::json::parse(metrics_file);
    EXPECT_EQ(metrics["node_status"]["node-cam0"]["stale_events"], 1);
    EXPECT_EQ(metrics["node_status"]["node-cam0"]["stale_at_end"], true);
    EXPECT_EQ(metrics["node_status"]["node-cam2"]["last_message"], "done");
    EXPECT_EQ(metrics["node_status"]["node-cam2"]["stale_events"], 0);
    // Tracks go on after the kill: lines from the last seconds, from cam2 and cam3.
    const auto lines = Lines(dir / "net/tracks.jsonl");
    ASSERT_FALSE(lines.empty());
    const auto last = io::ParseTrackStreamLine(lines.back());
    EXPECT_TRUE(last.camera_id == "cam2" || last.camera_id == "cam3") << last.camera_id;
    EXPECT_FALSE(last.tracks.empty());
}

// percept demo --network: a master and one node process per simulated camera over DDS loopback
// give the tracks of the one-process demo (up to message timing).
TEST(NetworkCli, DemoOverTheNetworkGivesTheOneProcessTracks) {
    test::TempDir dir;
    auto r = test::RunPercept("demo --duration 5 --estimator oracle --out one --snapshots 0 --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    r = test::RunPercept("demo --network --duration 5 --estimator oracle --out net --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err << test::ReadText(dir / "net/master.log");
    const auto m = Metrics(dir / "net");
    const auto one_metrics = Metrics(dir / "one");
    EXPECT_EQ(m["nodes"], 4);
    EXPECT_EQ(m["master"]["late"], 0) << m.dump(2);
    EXPECT_EQ(m["rejected"], 0);
    // Best effort over loopback: at most 1 % lost.
    EXPECT_GE(m["master"]["processed"].get<double>(), 0.99 * one_metrics["master"]["processed"].get<double>()) << m.dump(2);
    const auto one = Lines(dir / "one/tracks.jsonl"), net = Lines(dir / "net/tracks.jsonl");
    ASSERT_FALSE(one.empty());
    EXPECT_NEAR(static_cast<double>(net.size()), static_cast<double>(one.size()), 0.05 * static_cast<double>(one.size()));
    const auto a = SortedX(one.back()), b = SortedX(net.back());
    ASSERT_EQ(a.size(), b.size()) << one.back() << "\n" << net.back();
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 0.05);
    r = test::RunPercept("demo --network --deterministic --out x", dir.path());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("--deterministic is for the one-process run"), std::string::npos) << r.err;
}

// Clocks without NTP: one node 200 ms ahead and gaining 50 ppm, the other 200 ms behind. The
// master finds both offsets from the clock exchanges and tracks as well as with true clocks
// (within 5 %); without the correction (--clock-sync off) it does clearly worse.
TEST(NetworkCli, NodeClocksOff200MsAreCorrected) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 6 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(RunNetwork(dir.path(), "sync", "", {}), 0) << test::ReadText(dir / "sync.log");
    const std::vector<std::string> skew = {"--clock-offset 200 --clock-drift 50", "--clock-offset -200"};
    ASSERT_EQ(RunNetwork(dir.path(), "skew", "", skew), 0) << test::ReadText(dir / "skew.log");
    ASSERT_EQ(RunNetwork(dir.path(), "off", "--clock-sync off", skew), 0) << test::ReadText(dir / "off.log");
    const Accuracy sync = Score(dir / "sync/tracks.jsonl", dir / "rec"), skewed = Score(dir / "skew/tracks.jsonl", dir / "rec"),
                   off = Score(dir / "off/tracks.jsonl", dir / "rec");
    const std::string report = fmt::format("MPJPE {:.1f} / {:.1f} / {:.1f} mm, recall {:.3f} / {:.3f} / {:.3f} (sync / skew / off)",
                                           1e3 * sync.mpjpe_m, 1e3 * skewed.mpjpe_m, 1e3 * off.mpjpe_m, sync.recall, skewed.recall, off.recall);
    ASSERT_GT(sync.people, 100u) << report;
    ASSERT_GT(sync.recall, 0.8) << report;
    EXPECT_LE(skewed.mpjpe_m, 1.05 * sync.mpjpe_m + 0.002) << report;
    EXPECT_GE(skewed.recall, 0.95 * sync.recall) << report;
    EXPECT_TRUE(off.mpjpe_m > 1.3 * sync.mpjpe_m || off.recall < 0.8 * sync.recall) << report;
    const auto m = Metrics(dir / "skew");
    EXPECT_NEAR(m["node_status"]["node-cam0"]["clock"]["offset_ms"].get<double>(), 200, 1.5) << m.dump(2);
    EXPECT_NEAR(m["node_status"]["node-cam2"]["clock"]["offset_ms"].get<double>(), -200, 1.5) << m.dump(2);
    EXPECT_LT(m["node_status"]["node-cam0"]["clock"]["bound_ms"].get<double>(), 5.0);
    EXPECT_EQ(m["unsynced"], 0);
    EXPECT_EQ(m["master"]["late"], 0) << m.dump(2);
    std::cout << report << '\n';
}

// A node whose recording holds another calibration of its cameras (cam2 moved 10 cm) is refused
// and said once; the other node's outputs go on.
TEST(NetworkCli, ANodeWithAnotherCalibrationIsRefusedAndLoggedOnce) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 3 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    std::filesystem::copy(dir / "rec/network.yaml", dir / "master.yaml");
    NetworkInfo net = io::ReadNetworkYaml(dir / "master.yaml");
    for (auto& c : net.cameras)
        if (c.id == "cam2") c.T_world_cam.translation().x() += 0.1;
    io::WriteNetworkYaml(dir / "master.yaml", net);
    const std::string exe = PERCEPT_EXE, partition = Partition();
    const std::string cmd = "cd " + dir.path().string() + " && (" + exe + " master --network master.yaml --estimator oracle --out net" +
                            partition + "2>master.log & " + exe + " node --recording rec --cameras cam0,cam1 --estimator oracle --quiet" +
                            partition + "& " + exe + " node --recording rec --cameras cam2,cam3 --estimator oracle --quiet" + partition +
                            "; wait) >nodes.log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << test::ReadText(dir / "master.log");
    const std::string log = test::ReadText(dir / "master.log");
    const std::string said = "node node-cam2 holds another calibration of cameras cam2, cam3";
    const auto at = log.find(said);
    ASSERT_NE(at, std::string::npos) << log;
    EXPECT_EQ(log.find(said, at + 1), std::string::npos) << "said twice:\n" << log;
    EXPECT_EQ(log.find("node node-cam0 holds another"), std::string::npos) << log;
    // The node says so itself, from the master's calibration topic.
    const std::string nodes = test::ReadText(dir / "nodes.log");
    EXPECT_NE(nodes.find("node node-cam2: the master holds another calibration of camera(s) cam2 than this node"), std::string::npos)
        << nodes;
    EXPECT_EQ(nodes.find("node node-cam0: the master holds another"), std::string::npos) << nodes;
    const auto m = Metrics(dir / "net");
    EXPECT_EQ(m["node_status"]["node-cam2"]["calibration"], "mismatch");
    EXPECT_EQ(m["node_status"]["node-cam0"]["calibration"], "ok");
    EXPECT_GT(m["node_status"]["node-cam2"]["refused"].get<int>(), 100);
    EXPECT_EQ(m["node_status"]["node-cam0"]["refused"], 0);
    for (const auto& line : Lines(dir / "net/tracks.jsonl")) {
        const auto cam = io::ParseTrackStreamLine(line).camera_id;
        EXPECT_TRUE(cam == "cam0" || cam == "cam1") << cam;
    }
}

// kill -9 of a node mid-run and the node started again (same --start-at, so it joins the
// recording where it is): the master says it restarted, and its cameras are back to the end.
TEST(NetworkCli, ARestartedNodeIsReportedAndItsCamerasComeBack) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 8 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string exe = PERCEPT_EXE, partition = Partition();
    const std::string at = StartAt();
    const std::string node0 = exe + " node --recording rec --cameras cam0,cam1 --estimator oracle --quiet" + partition + at;
    const std::string cmd = "cd " + dir.path().string() + " && (" + exe +
                            " master --network rec/network.yaml --estimator oracle --out net --duration 14" + partition +
                            "2>master.log & " + node0 + "& victim=$!; " + exe +
                            " node --recording rec --cameras cam2,cam3 --estimator oracle" + partition + at +
                            "--quiet & sleep 4; kill -9 $victim; sleep 1; " + node0 + "; wait) >nodes.log 2>&1";
    std::system(cmd.c_str());  // the killed node makes the shell's status non-zero
    const std::string log = test::ReadText(dir / "master.log");
    EXPECT_NE(log.find("node node-cam0 restarted (cameras cam0, cam1)"), std::string::npos) << log;
    const auto m = Metrics(dir / "net");
    EXPECT_EQ(m["node_status"]["node-cam0"]["restarts"], 1) << m.dump(2);
    EXPECT_EQ(m["node_status"]["node-cam0"]["last_message"], "done");
    // At most the restarted node's first frames come after newer ones of the others (half a second).
    EXPECT_LE(m["master"]["late"].get<int>(), 30) << m.dump(2);
    // cam0 and cam1 are lost while the node is down (about 1 s) and come back after.
    const auto lines = Lines(dir / "net/tracks.jsonl");
    ASSERT_FALSE(lines.empty());
    const Stamp last = io::ParseTrackStreamLine(lines.back()).stamp_ns;
    bool cam0_at_end = false;
    for (const auto& line : lines) {
        const auto rec = io::ParseTrackStreamLine(line);
        if ((rec.camera_id == "cam0" || rec.camera_id == "cam1") && last - rec.stamp_ns < 1'500'000'000) cam0_at_end = true;
    }
    EXPECT_TRUE(cam0_at_end) << test::ReadText(dir / "nodes.log");
    EXPECT_GT(m["master"]["processed"].get<int>(), 300);
}

// kill -9 of the master mid-run and a new master started: the nodes go on publishing (they do
// not wait for it), and the new master has every person tracked again within 2 s of its
// first output.
TEST(NetworkCli, ARestartedMasterRebuildsTheTracksWithin2s) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 9 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string exe = PERCEPT_EXE, partition = Partition();
    const std::string at = StartAt();
    const std::string master = exe + " master --network rec/network.yaml --estimator oracle" + partition;
    const std::string cmd = "cd " + dir.path().string() + " && (" + master + "--out first 2>first.log & victim=$!; " + exe +
                            " node --recording rec --cameras cam0,cam1 --estimator oracle --quiet" + partition + at + "& " + exe +
                            " node --recording rec --cameras cam2,cam3 --estimator oracle --quiet" + partition + at +
                            "& sleep 5; kill -9 $victim; " + master + "--out second 2>second.log; wait) >nodes.log 2>&1";
    std::system(cmd.c_str());  // the killed master makes the shell's status non-zero
    const auto m = Metrics(dir / "second");
    EXPECT_EQ(m["nodes"], 2) << m.dump(2);  // both heartbeats, kept for a late master
    const auto lines = Lines(dir / "second/tracks.jsonl");
    ASSERT_FALSE(lines.empty()) << test::ReadText(dir / "second.log");
    io::RecordingReader reader(dir / "rec");
    auto truth = reader.ReadGroundTruth();
    const Stamp first = io::ParseTrackStreamLine(lines.front()).stamp_ns;
    std::optional<Stamp> all_tracked;
    for (const auto& line : lines) {
        const auto rec = io::ParseTrackStreamLine(line);
        const auto t = std::min_element(truth.begin(), truth.end(), [&](const auto& a, const auto& b) {
            return std::llabs(a.stamp_ns - rec.stamp_ns) < std::llabs(b.stamp_ns - rec.stamp_ns);
        });
        if (t != truth.end() && !t->people.empty() && rec.tracks.size() >= t->people.size()) {
            all_tracked = rec.stamp_ns;
            break;
        }
    }
    ASSERT_TRUE(all_tracked.has_value()) << lines.back();
    EXPECT_LT(ToSeconds(*all_tracked - first), 2.0);
    std::cout << fmt::format("every person tracked {:.2f} s after the new master's first output\n", ToSeconds(*all_tracked - first));
    EXPECT_GT(ToSeconds(first - truth.front().stamp_ns), 2.5);  // the second master came in mid-run
}

// The faults of a LAN injected at the master's intake: 10 % loss, 10 % duplicates, 10 %
// reordered, every output 100 ms late. The duplicates are dropped by the master, and the
// tracks stay within 10 % of the clean run's accuracy.
TEST(NetworkCli, LossDuplicatesReorderingAndDelayAreAbsorbed) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 6 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(RunNetwork(dir.path(), "clean", "", {}), 0) << test::ReadText(dir / "clean.log");
    ASSERT_EQ(RunNetwork(dir.path(), "faulty", "--inject-loss 0.1 --inject-duplicate 0.1 --inject-reorder 0.1 --inject-delay 100", {}), 0)
        << test::ReadText(dir / "faulty.log");
    const Accuracy clean = Score(dir / "clean/tracks.jsonl", dir / "rec"), faulty = Score(dir / "faulty/tracks.jsonl", dir / "rec");
    const std::string report = fmt::format("MPJPE {:.1f} / {:.1f} mm, recall {:.3f} / {:.3f} (clean / faulty)", 1e3 * clean.mpjpe_m,
                                           1e3 * faulty.mpjpe_m, clean.recall, faulty.recall);
    const auto m = Metrics(dir / "faulty");
    const double in = m["injected"]["in"].get<double>();
    EXPECT_NEAR(m["injected"]["lost"].get<double>() / in, 0.1, 0.03) << m.dump(2);
    EXPECT_NEAR(m["injected"]["duplicated"].get<double>() / in, 0.09, 0.03) << m.dump(2);
    EXPECT_GT(m["injected"]["reordered"].get<double>(), 0.05 * in);
    // Every duplicate that reached the master was dropped as one (or as late, when its first
    // copy was processed long before).
    EXPECT_GE(m["master"]["duplicates"].get<double>() + m["master"]["late"].get<double>(), m["injected"]["duplicated"].get<double>() * 0.9);
    EXPECT_LE(faulty.mpjpe_m, 1.10 * clean.mpjpe_m + 0.002) << report;
    EXPECT_GE(faulty.recall, 0.90 * clean.recall) << report;
    std::cout << report << '\n';
}

// percept master --udp: the tracks as OpenPTrack-style JSON, read by the C++ example client
// (and by the Python one where python3 is installed).
TEST(NetworkCli, TracksStreamAsJsonOverUdpToTheExampleClients) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 4 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    std::random_device rd;
    const int port = 20000 + static_cast<int>(rd() % 20000), port_py = port + 1;
    const bool python = std::system("python3 -c 'import json, socket' >/dev/null 2>&1") == 0;
    const std::string listeners = "cd " + dir.path().string() + " && (timeout 40 " + PERCEPT_UDP_LISTENER + " " +
                                  std::to_string(port) + " 20 >cpp.txt & " +
                                  (python ? std::string("timeout 40 python3 ") + PERCEPT_EXAMPLES_DIR + "/udp_listener.py " +
                                                std::to_string(port_py) + " 20 >py.txt & "
                                          : std::string()) +
                                  "wait; touch listeners.done) >/dev/null 2>&1 &";
    ASSERT_EQ(std::system(listeners.c_str()), 0);
    ASSERT_EQ(RunNetwork(dir.path(), "udp", "--udp 127.0.0.1:" + std::to_string(port) + " --udp localhost:" + std::to_string(port_py), {}), 0)
        << test::ReadText(dir / "udp.log");
    for (int i = 0; i < 100 && !std::filesystem::exists(dir / "listeners.done"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto m = Metrics(dir / "udp");
    EXPECT_EQ(m["udp"]["errors"], 0);
    EXPECT_GE(m["udp"]["packets"].get<int>(), 4 * m["track_lines"].get<int>());  // 2 packets x 2 targets per update
    EXPECT_LT(m["udp"]["largest_bytes"].get<int>(), 60000);
    const std::string cpp = test::ReadText(dir / "cpp.txt");
    EXPECT_NE(cpp.find(" skeleton "), std::string::npos) << cpp;
    EXPECT_NE(cpp.find(", head ("), std::string::npos) << cpp;
    if (python) {
        const std::string py = test::ReadText(dir / "py.txt");
        EXPECT_NE(py.find(" skeleton "), std::string::npos) << py;
        EXPECT_NE(py.find("head ("), std::string::npos) << py;
    } else {
        std::cout << "python3 is not installed: the Python example client was not run\n";
    }
}

TEST(NetworkCli, BadBusSettingsAreOneLine) {
    test::TempDir dir;
    auto r = test::RunPercept("master --network nowhere.yaml", dir.path());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err.rfind("percept: ", 0), 0u) << r.err;
    r = test::RunPercept("sim --scenario office-4cam --duration 1 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    // Each a one-line error naming the problem, exit 1.
    const std::pair<const char*, const char*> cases[] = {
        {"node --recording rec --domain 500 --wait 0", "domain id is 0..230"},
        {"master --network rec/network.yaml --partition 'a b'", "partition 'a b'"},
        {"node --recording rec --cameras cam9 --wait 0", "no camera 'cam9'"},
        {"node --wait 0", "needs one of --recording, --scenario or --live"},
        {"node --live openni2 --cameras cam0 --wait 0", "--live needs --network"},
        {"node --live openni2 --network rec/network.yaml --cameras cam0,cam1 --wait 0", "--live runs one camera"},
        // No sensor on a test machine: OpenNI2 finds none (or the build has no OpenNI2).
        {"node --live openni2 --network rec/network.yaml --cameras cam0 --wait 0", "OpenNI2"},
        {"node --scenario office-4cam --cameras cam9 --wait 0", "scenario office-4cam has no camera 'cam9'"},
        {"master --network rec/network.yaml --udp localhost:99999", "port is 1..65535"},
        {"master --network rec/network.yaml --udp no-such-host.invalid:9000", "UDP target no-such-host.invalid:9000"},
        {"master --network rec/network.yaml --inject-loss 1.5", "injected loss is a probability"},
        // The depth-level fusion runs in one process: person clouds do not go over DDS.
        {"node --recording rec --wait 0 --config " PERCEPT_SOURCE_DIR "/config/skeleton-depth.yaml", "skeleton.fuse runs in one-process runs"},
        {"master --network rec/network.yaml --config " PERCEPT_SOURCE_DIR "/config/skeleton-depth.yaml", "skeleton.fuse runs in one-process runs"},
    };
    for (const auto& [args, said] : cases) {
        r = test::RunPercept(args, dir.path());
        EXPECT_EQ(r.code, 1) << args;
        EXPECT_NE(r.err.find(said), std::string::npos) << args << ": " << r.err;
    }
}

}  // namespace
}  // namespace percept
