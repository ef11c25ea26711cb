// percept master and percept node as separate processes over DDS on this machine: the same
// tracks as the one-process run of the same recording.
#include "RunPercept.hpp"
#include "TestSupport.hpp"

#include "percept/io/TrackStream.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <random>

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

TEST(NetworkCli, MasterAndTwoNodesGiveTheOneProcessTracks) {
    test::TempDir dir;
    auto r = test::RunPercept("sim --scenario office-4cam --duration 4 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    r = test::RunPercept("run --recording rec --estimator oracle --out one --snapshots 0 --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    std::random_device rd;
    const std::string partition = " --partition test-" + std::to_string(rd()) + " ";
    const std::string exe = PERCEPT_EXE;
    const std::string cmd = "cd " + dir.path().string() + " && (" + exe + " master --network rec/network.yaml --estimator oracle --out net" +
                            partition + "--quiet & " + exe + " node --recording rec --cameras cam0,cam1 --estimator oracle" +
                            partition + "--quiet & " + exe + " node --recording rec --cameras cam2,cam3 --estimator oracle" +
                            partition + "--quiet; wait) >net.log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << test::ReadText(dir / "net.log");
    std::ifstream metrics_file(dir / "net/metrics.json");
    const auto metrics = nlohmann::json::parse(metrics_file);
    EXPECT_EQ(metrics["nodes"], 2);
    EXPECT_EQ(metrics["rejected"], 0);
    const auto one = Lines(dir / "one/tracks.jsonl"), net = Lines(dir / "net/tracks.jsonl");
    ASSERT_FALSE(one.empty());
    ASSERT_FALSE(net.empty());
    // The outputs arrive over loopback (best effort: the test allows 2 % lost under load; a few
    // may come after newer ones at the start and be dropped by the master's reordering).
    std::size_t frames = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "rec")) {
        if (e.is_directory() && std::filesystem::exists(e.path() / "index.csv")) frames += Lines(e.path() / "index.csv").size() - 1;
    }
    EXPECT_GE(static_cast<double>(metrics["received"].get<std::size_t>()), 0.98 * static_cast<double>(frames))
        << test::ReadText(dir / "net.log");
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
    EXPECT_NE(log.find("node node-cam0 is stale: no heartbeat for 3."), std::string::npos) << log;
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

TEST(NetworkCli, BadBusSettingsAreOneLine) {
    test::TempDir dir;
    auto r = test::RunPercept("master --network nowhere.yaml", dir.path());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err.rfind("percept: ", 0), 0u) << r.err;
    r = test::RunPercept("sim --scenario office-4cam --duration 1 --out rec --quiet", dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    r = test::RunPercept("node --recording rec --domain 500 --wait 0", dir.path());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("domain id is 0..230"), std::string::npos) << r.err;
    r = test::RunPercept("master --network rec/network.yaml --partition 'a b'", dir.path());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("partition 'a b'"), std::string::npos) << r.err;
    r = test::RunPercept("node --recording rec --cameras cam9 --wait 0", dir.path());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("no camera 'cam9'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace percept
