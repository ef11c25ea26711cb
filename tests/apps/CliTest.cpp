// The percept command as a user runs it: exit codes, one-line errors, help texts.
#include "RunPercept.hpp"
#include "TestSupport.hpp"

#include "percept/nn/ModelPath.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>

namespace percept {
namespace {

using Result = test::CommandResult;

Result Percept(const std::string& args) { return test::RunPercept(args); }

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(Cli, HelpListsEveryCommandAndExitsZero) {
    const Result r = Percept("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("info"), std::string::npos);
    EXPECT_NE(r.out.find("recording"), std::string::npos);
    for (const char* sub : {"info --help", "sim --help", "cloud --help", "record --help", "recording --help", "recording import --help",
                            "recording inspect --help", "pose --help", "demo --help", "run --help", "eval --help",
                            "detect --help", "train --help", "train person-classifier --help", "calibrate --help",
                            "calibrate board --help", "calibrate intrinsics --help", "calibrate network --help",
                            "calibrate refine --help", "calibrate simulate --help", "node --help", "master --help",
                            "view --help", "skeleton --help", "train body-parts --help", "config --help",
                            "config show --help", "config reference --help"}) {
        const Result h = Percept(sub);
        EXPECT_EQ(h.code, 0) << sub;
        EXPECT_GT(h.out.size(), 100u) << sub;
    }
    EXPECT_EQ(Percept("--version").out, "0.1.0\n");
}

TEST(Cli, UsageErrorsExitTwoWithOneLine) {
    for (const char* args : {"", "frobnicate", "info --bogus", "recording", "recording inspect",
                             "--log-level loud info", "config", "config show --config /nonexistent.yaml"}) {
        const Result r = Percept(args);
        EXPECT_EQ(r.code, 2) << args;
        EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
        EXPECT_EQ(r.err.rfind("percept: usage error: ", 0), 0u) << r.err;
    }
    EXPECT_NE(Percept("frobnicate").err.find("unknown command 'frobnicate'"), std::string::npos);
    // --help after an unknown command printed the main help and exited 0.
    for (const char* args : {"frobnicate --help", "recording frobnicate --help", "--log-level debug frobnicate -h",
                             "config frobnicate"}) {
        const Result r = Percept(args);
        EXPECT_EQ(r.code, 2) << args;
        EXPECT_NE(r.err.find("unknown command '"), std::string::npos) << args << ": " << r.err;
        EXPECT_EQ(r.out, "") << args;
    }
    EXPECT_NE(Percept("recording frobnicate").err.find("unknown command 'recording frobnicate'"), std::string::npos);
}

TEST(Cli, InfoIsHonestAboutTheBuild) {
    const Result r = Percept("info");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("percept 0.1.0"), std::string::npos);
    EXPECT_TRUE(r.out.find("CUDA:      enabled") != std::string::npos ||
                r.out.find("built without CUDA") != std::string::npos);
    EXPECT_NE(r.out.find("OpenCV 4."), std::string::npos);
    EXPECT_NE(r.out.find("data folders:"), std::string::npos);
    const Result j = Percept("info --json");
    EXPECT_EQ(j.code, 0);
    EXPECT_NE(j.out.find("\"model_folders\""), std::string::npos);
    // Every module of src/percept is listed.
    const auto at = r.out.find("modules:");
    ASSERT_NE(at, std::string::npos);
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at) + ",";
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(PERCEPT_SOURCE_DIR) / "src/percept"))
        if (e.is_directory()) {
            EXPECT_NE(line.find(" " + e.path().filename().string() + ","), std::string::npos) << line;
        }
}

// Non-finite numbers are usage errors for every floating-point option (CLI11's checks let
// "nan" through: `sim --duration nan` ran the scenario's whole length).
TEST(Cli, NonFiniteNumbersAreUsageErrors) {
    const std::string existing = std::string(PERCEPT_SOURCE_DIR) + "/README.md";
    for (const std::string& args : {std::string("sim --scenario office-4cam --duration nan --out /tmp/percept-nan"),
                                   std::string("eval --duration inf"), "pose --radius -inf " + existing,
                                   std::string("eval pose2d --data . --threshold nan")}) {
        const Result r = Percept(args);
        EXPECT_EQ(r.code, 2) << args;
        EXPECT_NE(r.err.find("must be a finite number"), std::string::npos) << args << ": " << r.err;
    }
}

// `percept config show` prints the shipped defaults file; with --config, a file's effective
// configuration (its values, the rest at the defaults), and a mistake names its line and key.
TEST(Cli, ConfigShowsTheDefaultsAndAFilesEffectiveConfiguration) {
    const Result d = Percept("config show");
    EXPECT_EQ(d.code, 0) << d.err;
    EXPECT_EQ(d.out, test::ReadText(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/pipeline.yaml"));
    test::TempDir dir;
    test::WriteText(dir / "mine.yaml", "tracker:\n  timeout_s: 2.5\n");
    const Result m = Percept("config show --config " + (dir / "mine.yaml").string());
    EXPECT_EQ(m.code, 0) << m.err;
    EXPECT_NE(m.out.find("  timeout_s: 2.5 "), std::string::npos);
    EXPECT_NE(m.out.find("  gate_chi2: 25.9 "), std::string::npos);  // a default beside it
    test::WriteText(dir / "bad.yaml", "tracker:\n  timeout_s: 2.5\n  confirm_hits: -1\n");
    const Result b = Percept("config show --config " + (dir / "bad.yaml").string());
    EXPECT_EQ(b.code, 1);
    EXPECT_EQ(Lines(b.err), 1) << b.err;
    EXPECT_NE(b.err.find("bad.yaml:3"), std::string::npos) << b.err;
    EXPECT_NE(b.err.find("tracker.confirm_hits: must be >= 1"), std::string::npos) << b.err;
    const Result r = Percept("config reference");
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(r.out, test::ReadText(std::filesystem::path(PERCEPT_SOURCE_DIR) / "docs/config.md"));
}

// Out-of-range option values are usage errors with a short message (a negative eval duration
// ran the whole scenario; sim --duration 1e300 failed inside the simulator with exit 1; CLI11's
// own range message printed DBL_MAX in full).
TEST(Cli, OutOfRangeOptionValuesAreShortUsageErrors) {
    for (const std::string& args : {std::string("eval --duration -1"), std::string("demo --duration -5"),
                                   std::string("sim --scenario office-4cam --duration 1e300 --out /tmp/percept-long"),
                                   std::string("sim --scenario office-4cam --duration 0 --out /tmp/percept-zero"),
                                   std::string("master --stale 0"), std::string("train person-classifier --duration -2")}) {
        const Result r = Percept(args);
        EXPECT_EQ(r.code, 2) << args << ": " << r.err;
        EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
        EXPECT_NE(r.err.find("must be"), std::string::npos) << args << ": " << r.err;
        EXPECT_LT(r.err.size(), 200u) << r.err;
    }
}

// An error that quotes a binary file (or a huge line) reaches the terminal as one printable
// line: bytes that are not UTF-8 and control characters as \xHH, the length capped.
TEST(Cli, ErrorsQuotingBinaryFilesArePrintable) {
    test::TempDir dir;
    std::string junk = "\xc3\xa9t\xe9\x01\x1b[31m";
    for (int i = 0; i < 20000; ++i) junk += static_cast<char>("\x80\xff\x07" "ab"[i % 5]);
    test::WriteText(dir / "junk.pcd", junk + "\n");
    const Result r = Percept("fall classify " + (dir / "junk.pcd").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("junk.pcd:1: unexpected PCD header line"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("\xc3\xa9t\\xe9\\x01\\x1b[31m"), std::string::npos) << r.err;  // é kept, the rest escaped
    EXPECT_NE(r.err.find(" more bytes)"), std::string::npos) << r.err.size();
    EXPECT_LT(r.err.size(), 2200u);
    for (char c : r.err) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << int(c);
}

TEST(Cli, RuntimeFailureExitsOneWithOneLineNamingTheFile) {
    test::TempDir dir;
    const Result r = Percept("recording inspect " + (dir / "none").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("percept: error: "), std::string::npos);
    EXPECT_NE(r.err.find("none: no such recording folder"), std::string::npos);
    test::WriteText(dir / "network.yaml", "format: percept-network\nversion: 1\ncameras:\n  - id: a\n    strems: [depth]\n");
    const Result bad = Percept("recording inspect " + dir.path().string());
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("network.yaml:5: unknown key 'strems' in cameras[0]"), std::string::npos) << bad.err;
    // A truncated PNG or JPEG: the decoder's reason is in percept's one line, nothing before it.
    const auto photo = nn::TryFindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / "sample1.jpg");
    if (photo.empty()) GTEST_SKIP() << "sample photos not found: run scripts/fetch-models.sh";
    const std::string jpeg = test::ReadText(photo);
    test::WriteText(dir / "cut.jpg", jpeg.substr(0, jpeg.size() / 2));
    const Result cut = Percept("faces embed " + (dir / "cut.jpg").string());
    EXPECT_EQ(cut.code, 1);
    EXPECT_EQ(Lines(cut.err), 1) << cut.err;
    EXPECT_EQ(cut.err.rfind("percept: error: ", 0), 0u) << cut.err;
    EXPECT_NE(cut.err.find("corrupt or truncated (libjpeg: "), std::string::npos) << cut.err;
}

TEST(Cli, ImportsTheRealFrameAndInspectsIt) {
    PERCEPT_REQUIRE_DATA(dir, "pcl_people/grabber_sequences");
    test::TempDir tmp;
    const std::string stem = (dir / "frame_20121214T142255.814212").string();
    const std::string out = (tmp / "rec").string();
    const Result r = Percept("recording import --depth " + stem + "_depth.tiff --color " + stem +
                         "_rgb.tiff --intrinsics " + stem + ".xml --sensor kinect1 --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("640x480 fx=525.000"), std::string::npos);
    const Result again = Percept("recording import --depth " + stem + "_depth.tiff --intrinsics " +
                             stem + ".xml --out " + out);
    EXPECT_EQ(again.code, 1);
    EXPECT_NE(again.err.find("already holds a recording"), std::string::npos);
    const Result inspect = Percept("recording inspect --check " + out);
    EXPECT_EQ(inspect.code, 0) << inspect.err;
    EXPECT_NE(inspect.out.find("cam0: kinect1 [depth color]"), std::string::npos) << inspect.out;
    EXPECT_NE(inspect.out.find("1 frames read, 0 unreadable"), std::string::npos);
    std::filesystem::remove(std::filesystem::path(out) / "cam0/depth/000000.png");
    const Result broken = Percept("recording inspect --check --log-level error " + out);
    EXPECT_EQ(broken.code, 1);
    EXPECT_NE(broken.out.find("0 frames read, 1 unreadable"), std::string::npos) << broken.out;
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

TEST(Cli, SimListsTheScenariosAndWritesARecording) {
    const Result list = Percept("sim --list");
    EXPECT_EQ(list.code, 0);
    for (const char* name : {"office-4cam", "crowd-8cam", "home-patrol", "dark-2cam", "single-person-2kinect1", "office-return", "solo-2kinect1"}) {
        EXPECT_NE(list.out.find(name), std::string::npos) << name;
    }
    EXPECT_EQ(list.out.find("invalid"), std::string::npos) << list.out;
    test::TempDir tmp;
    const std::string out = (tmp / "rec").string();
    const Result sim = Percept("sim --scenario single-person-2kinect1 --duration 0.3 --quiet --out " + out);
    ASSERT_EQ(sim.code, 0) << sim.err;
    EXPECT_NE(sim.out.find("frames in"), std::string::npos);
    const Result inspect = Percept("recording inspect --check " + out);
    EXPECT_EQ(inspect.code, 0) << inspect.err;
    EXPECT_NE(inspect.out.find("k0: kinect1 [depth color ir]"), std::string::npos) << inspect.out;
    EXPECT_NE(inspect.out.find("ground truth: 9 stamps"), std::string::npos) << inspect.out;
    const Result preview = Percept("sim --scenario dark-2cam --preview " + (tmp / "pv").string());
    EXPECT_EQ(preview.code, 0) << preview.err;
    EXPECT_TRUE(std::filesystem::exists(tmp / "pv/cam0_depth.png"));
    EXPECT_TRUE(std::filesystem::exists(tmp / "pv/cam0_ir.png"));
    EXPECT_FALSE(std::filesystem::exists(tmp / "pv/cam0_color.png"));  // dark: no color stream
}

TEST(Cli, SimRejectsBadScenariosWithTheLine) {
    test::TempDir tmp;
    test::WriteText(tmp / "bad.yaml", "scenario: x\nduration_s: 1\nroom: {size: [4, 4]}\ncameras: []\nwalls: 3\n");
    const Result r = Percept("sim --scenario " + (tmp / "bad.yaml").string() + " --out " + (tmp / "o").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("bad.yaml:5: unknown key 'walls'"), std::string::npos) << r.err;
    const Result missing = Percept("sim --scenario no-such-scenario --out " + (tmp / "o").string());
    EXPECT_EQ(missing.code, 1);
    EXPECT_NE(missing.err.find("no scenario 'no-such-scenario'"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

TEST(Cli, CloudConvertsTheRealFrameAndASimulatedRecording) {
    test::TempDir tmp;
    const std::string rec = (tmp / "rec").string();
    ASSERT_EQ(Percept("sim --scenario office-4cam --duration 0.2 --quiet --out " + rec).code, 0);
    const Result ply = Percept("cloud --recording " + rec + " --camera cam1 --filter --world --out " + (tmp / "c.ply").string());
    ASSERT_EQ(ply.code, 0) << ply.err;
    EXPECT_NE(ply.out.find("217088 points"), std::string::npos) << ply.out;
    const Result all = Percept("cloud --recording " + rec + " --camera cam0 --all --point-color ir --out " + (tmp / "all").string());
    ASSERT_EQ(all.code, 0) << all.err;
    EXPECT_TRUE(std::filesystem::exists(tmp / "all/cam0_000000.pcd") || std::filesystem::exists(tmp / "all/cam0_000001.pcd"));
    const Result cuda = Percept("cloud --recording " + rec + " --device cuda --out " + (tmp / "g.pcd").string());
    if (cuda.code != 0) {  // without a GPU: one clear line
        EXPECT_EQ(cuda.code, 1);
        EXPECT_NE(cuda.err.find("CUDA"), std::string::npos) << cuda.err;
    }
    const Result none = Percept("cloud --out " + (tmp / "x.pcd").string());
    EXPECT_EQ(none.code, 2);
    EXPECT_NE(none.err.find("give either --recording or --depth"), std::string::npos) << none.err;
    const Result frame = Percept("cloud --recording " + rec + " --frame 99999 --out " + (tmp / "y.pcd").string());
    EXPECT_EQ(frame.code, 1);
    EXPECT_NE(frame.err.find("has no frame 99999"), std::string::npos) << frame.err;

    PERCEPT_REQUIRE_DATA(dir, "pcl_people/grabber_sequences");
    const std::string stem = (dir / "frame_20121214T142255.814212").string();
    const Result real = Percept("cloud --depth " + stem + "_depth.tiff --color " + stem + "_rgb.tiff --intrinsics " +
                                stem + ".xml --out " + (tmp / "desk.pcd").string());
    ASSERT_EQ(real.code, 0) << real.err;
    EXPECT_NE(real.out.find("307200 points, 271575 valid"), std::string::npos) << real.out;
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

TEST(Cli, RecordWithoutASensorFailsInOneLine) {
    test::TempDir tmp;
    const Result r = Percept("record --frames 3 --timeout-ms 500 --out " + (tmp / "rec").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_TRUE(r.err.find("no device found") != std::string::npos ||
                r.err.find("built without OpenNI2") != std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp / "rec"));  // nothing half-written
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

TEST(Cli, PoseFindsThePeopleOfARealPhotoAndLiftsASimulatedFrame) {
    test::TempDir tmp;
    const Result usage = Percept("pose " + (tmp / "missing.jpg").string());
    EXPECT_EQ(usage.code, 2);
    test::WriteText(tmp / "broken.jpg", "not a jpeg");
    const Result openpose = Percept("pose --estimator openpose " + (tmp / "broken.jpg").string());
    EXPECT_EQ(openpose.code, 2);
    EXPECT_NE(openpose.err.find("needs --model"), std::string::npos) << openpose.err;
    const Result nodepthk = Percept("pose --depth " + (tmp / "broken.jpg").string() + " " + (tmp / "broken.jpg").string());
    EXPECT_EQ(nodepthk.code, 2);
    EXPECT_NE(nodepthk.err.find("--depth needs --intrinsics"), std::string::npos) << nodepthk.err;

    const auto photo = nn::TryFindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / "sample4.jpg");
    if (photo.empty() || nn::TryFindModelFile(nn::kPoseNetModel).empty())
        GTEST_SKIP() << "PoseNet or the sample photos not found: run scripts/fetch-models.sh";
    const Result broken = Percept("pose --out " + tmp.path().string() + " " + (tmp / "broken.jpg").string());
    EXPECT_EQ(broken.code, 1);
    EXPECT_EQ(Lines(broken.err), 1) << broken.err;
    EXPECT_NE(broken.err.find("broken.jpg"), std::string::npos) << broken.err;

    const Result r = Percept("pose --out " + (tmp / "drawn").string() + " " + photo.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("sample4.jpg: 4 people"), std::string::npos) << r.out;
    EXPECT_TRUE(std::filesystem::exists(tmp / "drawn" / "sample4-pose.png"));

    // A simulated Kinect v2 frame: the people PoseNet finds get 3D joints from the depth.
    const std::string rec = (tmp / "rec").string();
    ASSERT_EQ(Percept("sim --scenario office-4cam --duration 0.7 --quiet --out " + rec).code, 0);
    test::WriteText(tmp / "k.yaml", "width: 512\nheight: 424\nfx: 365.5\nfy: 365.5\ncx: 255.5\ncy: 211.5\n");
    const Result lifted = Percept("pose --no-draw --json --depth " + rec + "/cam0/depth/000019.png --intrinsics " +
                                  (tmp / "k.yaml").string() + " " + rec + "/cam0/color/000019.jpg");
    ASSERT_EQ(lifted.code, 0) << lifted.err;
    EXPECT_NE(lifted.out.find("\"xyz_m\""), std::string::npos) << lifted.out;
}

// The main job as the README runs it: the simulated office through the whole pipeline.
TEST(Cli, DemoRunsTheMainJobAndLeavesItsOutputs) {
    test::TempDir tmp;
    const std::string out = (tmp / "demo").string();
    const Result r = Percept("demo --duration 2 --snapshots 2 --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("3 track(s) seen"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("0 ID switch(es)"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("100%"), std::string::npos) << r.err;  // progress
    for (const char* f : {"tracks.jsonl", "metrics.json", "top_view.png", "snapshots.png"})
        EXPECT_GT(std::filesystem::file_size(tmp / "demo" / f), 1000u) << f;
    const std::string metrics = test::ReadText(tmp / "demo/metrics.json");
    for (const char* key : {"\"mpjpe_m\"", "\"reprojection_px\"", "\"mota\"", "\"frames_per_second\"", "\"camera\": \"cam3\""})
        EXPECT_NE(metrics.find(key), std::string::npos) << key;
    const std::string tracks = test::ReadText(tmp / "demo/tracks.jsonl");
    EXPECT_NE(tracks.find("\"left_wrist\""), std::string::npos);
    EXPECT_GT(Lines(tracks), 50);

    const Result bad = Percept("demo --duration 1 --config " + (tmp / "demo/metrics.json").string() + " --out " + out);
    EXPECT_EQ(bad.code, 1);  // not a pipeline config: one line naming the file
    EXPECT_EQ(Lines(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("metrics.json"), std::string::npos) << bad.err;
    EXPECT_EQ(Percept("demo --estimator magic").code, 2);
    const Result dark = Percept("demo --scenario dark-2cam --estimator posenet --out " + out);
    EXPECT_EQ(dark.code, 1);
    EXPECT_NE(dark.err.find("dark"), std::string::npos) << dark.err;
}

TEST(Cli, RunTracksARecordingAndScoresItAgainstItsTruth) {
    test::TempDir tmp;
    const std::string rec = (tmp / "rec").string();
    ASSERT_EQ(Percept("sim --scenario office-4cam --duration 1.5 --quiet --out " + rec).code, 0);
    const Result r = Percept("run --quiet --snapshots 1 --recording " + rec + " --out " + (tmp / "run").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("accuracy on cam0"), std::string::npos) << r.out;
    EXPECT_NE(test::ReadText(tmp / "run/metrics.json").find("\"mota\""), std::string::npos);
    // At one line a second, the 1.5 s run still ends with a line of its final state (tracks
    // confirmed after the first line was written).
    const Result slow = Percept("run --quiet --track-rate 1 --recording " + rec + " --out " + (tmp / "slow").string());
    ASSERT_EQ(slow.code, 0) << slow.err;
    const std::string lines = test::ReadText(tmp / "slow/tracks.jsonl");
    EXPECT_EQ(Lines(lines), 3) << lines;  // t = 0, t = 1 s, and the end
    const std::string last = lines.substr(lines.rfind('{', lines.rfind("\"stamp_ns\"")));
    EXPECT_NE(last.find("\"left_wrist\""), std::string::npos) << last;
    // A deleted and a truncated image: their frames are skipped and counted, the run finishes
    // with its outputs, threaded and deterministic.
    std::filesystem::remove(tmp / "rec/cam0/color/000005.jpg");
    const std::string depth7 = (tmp / "rec/cam1/depth/000007.png").string();
    test::WriteText(depth7, test::ReadText(depth7).substr(0, 100));
    for (const char* mode : {"", " --deterministic"}) {
        const Result broken = Percept("run --quiet" + std::string(mode) + " --recording " + rec + " --out " +
                                      (tmp / "broken").string());
        ASSERT_EQ(broken.code, 0) << mode << broken.err;
        EXPECT_NE(broken.out.find("2 unreadable frame(s) skipped"), std::string::npos) << broken.out;
        EXPECT_NE(test::ReadText(tmp / "broken/metrics.json").find("\"skipped_frames\": 2"), std::string::npos);
        EXPECT_GT(std::filesystem::file_size(tmp / "broken/tracks.jsonl"), 1000u);
    }
    test::WriteText(tmp / "huge.yaml", "tracker:\n  default_joint_sigma_m: 1.0e+300\n");
    const Result huge = Percept("run --quiet --recording " + rec + " --config " + (tmp / "huge.yaml").string());
    EXPECT_EQ(huge.code, 1);
    EXPECT_NE(huge.err.find("default_joint_sigma_m"), std::string::npos) << huge.err;
    // Without ground truth the oracle cannot run: a clear error, not an empty result.
    std::filesystem::remove_all(tmp / "rec/groundtruth");
    const Result no_truth = Percept("run --recording " + rec + " --out " + (tmp / "run2").string());
    EXPECT_EQ(no_truth.code, 1);
    EXPECT_NE(no_truth.err.find("--estimator posenet"), std::string::npos) << no_truth.err;
    EXPECT_EQ(Percept("run --recording " + (tmp / "nowhere").string()).code, 2);
}

TEST(Cli, RecordingCalibrationConvertsPanopticAndShelf) {
    test::TempDir tmp;
    test::WriteText(tmp / "calib.json", R"({"cameras": [{"name": "00_00", "type": "hd", "resolution": [1920, 1080],
        "K": [[1400, 0, 950], [0, 1400, 540], [0, 0, 1]], "distCoef": [0, 0, 0, 0, 0],
        "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [[0], [100], [300]]}]})");
    const std::string out = (tmp / "network.yaml").string();
    const Result r = Percept("recording calibration " + (tmp / "calib.json").string() + " --format panoptic --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("1 cameras"), std::string::npos) << r.out;
    EXPECT_NE(test::ReadText(out).find("00_00"), std::string::npos);
    EXPECT_EQ(Percept("recording calibration " + (tmp / "calib.json").string() + " --format kinect --out " + out).code, 2);
    const Result bad = Percept("recording calibration " + (tmp / "calib.json").string() + " --format shelf --out " + out);
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("calib.json"), std::string::npos) << bad.err;
    PERCEPT_REQUIRE_DATA(dir, "shelf_4dassoc");
    const Result shelf = Percept("recording calibration " + (dir / "calibration.json").string() + " --format shelf --out " + out);
    ASSERT_EQ(shelf.code, 0) << shelf.err;
    EXPECT_NE(shelf.out.find("5 cameras"), std::string::npos) << shelf.out;
}

TEST(Cli, ImportCamerasFromAnOpenCvCalibrationAndImageFolders) {
    test::TempDir tmp;
    test::WriteText(tmp / "c0.yaml", "%YAML:1.0\n---\nimage_width: 8\nimage_height: 6\ncamera_matrix: [10., 0., 4., 0., 10., 3., 0., 0., 1.]\n"
                                     "R: [1., 0., 0., 0., 1., 0., 0., 0., 1.]\nT: [0., 0., 2000.]\n");
    std::filesystem::create_directories(tmp / "c0");
    for (int i = 0; i < 3; ++i)
        test::WriteText(tmp / "c0" / ("f" + std::to_string(i) + ".ppm"), "P6 8 6 255\n" + std::string(8 * 6 * 3, char(40 * i)));
    const std::string rec = (tmp / "rec").string();
    const Result r = Percept("recording import-cameras --calibration " + (tmp / "c0.yaml").string() +
                             " --format opencv --unit-m 0.001 --color c0=" + (tmp / "c0").string() + " --rate 10 --out " + rec);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("c0 [color] 3 frames at 10.00 Hz"), std::string::npos) << r.out;
    const Result inspect = Percept("recording inspect --check " + rec);
    ASSERT_EQ(inspect.code, 0) << inspect.err;
    EXPECT_NE(inspect.out.find("3 frames"), std::string::npos) << inspect.out;
    // Capture times from a file, in milliseconds.
    test::WriteText(tmp / "c0.txt", "0\n40\n120\n");
    const Result stamped = Percept("recording import-cameras --calibration " + (tmp / "c0.yaml").string() +
                                   " --format opencv --color c0=" + (tmp / "c0").string() + " --stamps c0=" +
                                   (tmp / "c0.txt").string() + " --stamp-unit ms --out " + rec + "s");
    ASSERT_EQ(stamped.code, 0) << stamped.err;
    const Result stamped_inspect = Percept("recording inspect " + rec + "s");
    EXPECT_NE(stamped_inspect.out.find("0.120 s"), std::string::npos) << stamped_inspect.out;  // the span
    EXPECT_EQ(Percept("recording import-cameras --calibration " + (tmp / "c0.yaml").string() +
                      " --format opencv --color c0=" + (tmp / "c0").string() + " --stamps c0=" +
                      (tmp / "c0.txt").string() + " --stamp-unit min --out " + rec + "m").code, 2);
    // No calibration given, a camera the calibration lacks.
    EXPECT_EQ(Percept("recording import-cameras --color c0=" + (tmp / "c0").string() + " --out " + rec + "2").code, 2);
    const Result unknown = Percept("recording import-cameras --calibration " + (tmp / "c0.yaml").string() +
                                   " --format opencv --color c9=" + (tmp / "c0").string() + " --out " + rec + "3");
    EXPECT_EQ(unknown.code, 1);
    EXPECT_NE(unknown.err.find("'c9' is not in the calibration"), std::string::npos) << unknown.err;
}

TEST(Cli, EvalShelfWritesPcpPerActorAndRefusesAMissingFolder) {
    EXPECT_EQ(Percept("eval shelf --data /nonexistent/shelf").code, 2);  // a usage error
    test::TempDir tmp;
    std::filesystem::create_directories(tmp / "empty");
    const Result bad = Percept("eval shelf --data " + (tmp / "empty").string());
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("calibration.json"), std::string::npos) << bad.err;
    PERCEPT_REQUIRE_DATA(dir, "shelf_4dassoc");
    const std::string json = (tmp / "shelf.json").string(), md = (tmp / "shelf.md").string();
    const std::string estimates = (tmp / "estimates.jsonl").string();
    const Result r = Percept("eval shelf --data " + dir.string() + " --frames 30 --json " + json + " --out " + md +
                             " --estimates " + estimates);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string lines = test::ReadText(estimates);
    EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 30);
    EXPECT_NE(lines.find("\"estimates\":[{\"id\""), std::string::npos);
    EXPECT_NE(r.out.find("4D Association (CVPR 2020), published | 99.0 | 96.2 | 97.6 | 97.6"), std::string::npos);
    const std::string j = test::ReadText(json);
    for (const char* key : {"\"actor1\"", "\"actor2\"", "\"actor3\"", "\"average\"", "\"frames_per_second\""})
        EXPECT_NE(j.find(key), std::string::npos) << key;
    EXPECT_EQ(test::ReadText(md), r.out);
}

TEST(Cli, EvalComparesCameraCountsAndBaselines) {
    test::TempDir tmp;
    const Result r = Percept("eval --duration 2 --cameras 1,4 --out " + (tmp / "r.md").string() + " --json " +
                             (tmp / "r.json").string());
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* row : {"| 1 | UKF |", "| 4 | UKF |", "| 4 | MAF_30 |", "| 4 | MAF_40 |", "| 4 | single-view average |"})
        EXPECT_NE(r.out.find(row), std::string::npos) << row;
    EXPECT_EQ(test::ReadText(tmp / "r.md").substr(0, 20), r.out.substr(0, 20));
    EXPECT_NE(test::ReadText(tmp / "r.json").find("\"id_switches\""), std::string::npos);
    EXPECT_EQ(Percept("eval --duration 1 --cameras 9").code, 1);  // more cameras than the scenario has
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

TEST(Cli, DetectFindsPeopleInARecordingAndNoneOnTheRealDesk) {
    test::TempDir tmp;
    const std::string rec = (tmp / "rec").string();
    ASSERT_EQ(Percept("sim --scenario office-4cam --duration 0.5 --quiet --no-labels --out " + rec).code, 0);
    const Result r = Percept("detect --recording " + rec + " --camera cam1 --draw " + (tmp / "d.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("ground calibrated"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("person "), std::string::npos) << r.out;
    EXPECT_GT(std::filesystem::file_size(tmp / "d.png"), 1000u);
    const Result all = Percept("detect --recording " + rec + " --camera cam0 --all --estimate-ground --camera-height 2.6");
    ASSERT_EQ(all.code, 0) << all.err;
    EXPECT_NE(all.out.find("ground estimated"), std::string::npos) << all.out;
    EXPECT_NE(all.out.find("ground tracked"), std::string::npos) << all.out;
    EXPECT_EQ(Percept("detect --intrinsics x.xml").code, 2);
    const Result bad = Percept("detect --recording " + rec + " --classifier " + (tmp / "rec/network.yaml").string());
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("not a percept person classifier"), std::string::npos) << bad.err;

    PERCEPT_REQUIRE_DATA(dir, "pcl_people");
    const std::string stem = (dir / "grabber_sequences/frame_20121214T142255.814212").string();
    const std::string files = "--depth " + stem + "_depth.tiff --color " + stem + "_rgb.tiff --intrinsics " + stem + ".xml";
    const Result desk = Percept("detect " + files);
    ASSERT_EQ(desk.code, 0) << desk.err;
    EXPECT_NE(desk.out.find("ground estimated"), std::string::npos) << desk.out;
    EXPECT_NE(desk.out.find(" 0 people"), std::string::npos) << desk.out;
    const Result pcl = Percept("detect " + files + " --pcl-classifier " +
                               (dir / "trainedLinearSVMForPeopleDetectionWithHOG.yaml").string());
    ASSERT_EQ(pcl.code, 0) << pcl.err;
    EXPECT_NE(pcl.out.find("PCL HOG"), std::string::npos) << pcl.out;
    EXPECT_NE(pcl.out.find(" 0 people"), std::string::npos) << pcl.out;
}

// detect on files and imports: the cloud's own RGB feeds the classifier, a missing image is an
// error (or --no-classifier), --image ir without IR is an error, an identity-pose import gets
// an estimated floor instead of one through the camera, and --draw works from a bare cloud.
TEST(Cli, DetectOnCloudsAndImportsSaysWhatItUses) {
    test::TempDir tmp;
    const std::string rec = (tmp / "rec").string();
    ASSERT_EQ(Percept("sim --scenario office-4cam --duration 0.2 --quiet --no-labels --out " + rec).code, 0);
    test::WriteText(tmp / "k.yaml", "width: 512\nheight: 424\nfx: 365.5\nfy: 365.5\ncx: 255.5\ncy: 211.5\n");
    const std::string k = (tmp / "k.yaml").string(), depth = rec + "/cam1/depth/000000.png";
    ASSERT_EQ(Percept("cloud --recording " + rec + " --camera cam1 --point-color rgb --out " + (tmp / "c.pcd").string()).code, 0);
    const Result rgb = Percept("detect --pcd " + (tmp / "c.pcd").string() + " --intrinsics " + k + " --draw " +
                               (tmp / "d.png").string());
    ASSERT_EQ(rgb.code, 0) << rgb.err;
    EXPECT_NE(rgb.out.find("the cloud's own RGB is the color image"), std::string::npos) << rgb.out;
    EXPECT_NE(rgb.out.find("HOG + linear SVM (color"), std::string::npos) << rgb.out;
    EXPECT_GT(std::filesystem::file_size(tmp / "d.png"), 1000u);
    ASSERT_EQ(Percept("cloud --recording " + rec + " --camera cam1 --point-color none --out " + (tmp / "n.pcd").string()).code, 0);
    const Result bare = Percept("detect --pcd " + (tmp / "n.pcd").string() + " --intrinsics " + k);
    EXPECT_EQ(bare.code, 1);
    EXPECT_NE(bare.err.find("--no-classifier"), std::string::npos) << bare.err;
    const Result drawn = Percept("detect --pcd " + (tmp / "n.pcd").string() + " --intrinsics " + k +
                                 " --no-classifier --draw " + (tmp / "n.png").string());
    ASSERT_EQ(drawn.code, 0) << drawn.err;
    EXPECT_GT(std::filesystem::file_size(tmp / "n.png"), 1000u);
    EXPECT_EQ(Percept("detect --depth " + depth + " --intrinsics " + k).code, 1);
    const std::string imp = (tmp / "imp").string();
    ASSERT_EQ(Percept("recording import --depth " + depth + " --color " + rec + "/cam1/color/000000.jpg --intrinsics " + k +
                      " --out " + imp).code, 0);
    const Result imported = Percept("detect --recording " + imp);
    ASSERT_EQ(imported.code, 0) << imported.err;
    EXPECT_NE(imported.out.find("the floor is estimated from the cloud"), std::string::npos) << imported.out;
    EXPECT_NE(imported.out.find("ground estimated"), std::string::npos) << imported.out;
    EXPECT_EQ(imported.out.find(" 0 people"), std::string::npos) << imported.out;
    const Result ir = Percept("detect --recording " + imp + " --image ir");
    EXPECT_EQ(ir.code, 1);
    EXPECT_NE(ir.err.find("has no ir image"), std::string::npos) << ir.err;
}

// percept view: a finished run's tracks replayed; what it cannot replay is one line naming it.
TEST(Cli, ViewRefusesWhatItCannotReplayInOneLine) {
    test::TempDir dir;
    std::ofstream(dir / "bad.jsonl") << R"({"stamp_ns": 1, "camera": "a", "tracks": [], "people": []})" << "\n{not json\n";
    std::ofstream(dir / "back.jsonl") << R"({"stamp_ns": 5, "camera": "a", "tracks": [], "people": []})" << "\n"
                                      << R"({"stamp_ns": 4, "camera": "a", "tracks": [], "people": []})" << "\n";
    std::ofstream(dir / "empty.jsonl") << "";
    struct Case {
        std::string args, said;
    };
    const std::vector<Case> cases = {
        {"view", "give --tracks FILE"},
        {"view --tracks " + (dir / "none.jsonl").string(), "is not a file"},
        {"view --tracks " + (dir / "bad.jsonl").string(), "bad.jsonl:2: not a track stream line"},
        {"view --tracks " + (dir / "back.jsonl").string(), "back.jsonl:2: stamps go back in time"},
        {"view --tracks " + (dir / "empty.jsonl").string(), "holds no track stream line"},
        {"view --tracks " + (dir / "back.jsonl").string() + " --speed 0", "--speed must be in 0.1..16"},
        {"view --tracks " + (dir / "bad.jsonl").string() + " --listen nowhere", "bad.jsonl:2"},
    };
    for (const Case& c : cases) {
        const Result r = Percept(c.args);
        EXPECT_EQ(r.code, 1) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.said), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_EQ(Lines(r.err), 1) << c.args << "\n" << r.err;
    }
    std::ofstream(dir / "ok.jsonl") << R"({"stamp_ns": 1, "camera": "a", "tracks": [], "people": []})" << "\n";
    const Result r = Percept("view --tracks " + (dir / "ok.jsonl").string() + " --listen 300.0.0.1:80");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("300.0.0.1 is not an IPv4 address"), std::string::npos) << r.err;
    const Result nomap = Percept("view --tracks " + (dir / "ok.jsonl").string() + " --map " + (dir / "none.yaml").string());
    EXPECT_EQ(nomap.code, 1) << nomap.err;
    EXPECT_NE(nomap.err.find("none.yaml"), std::string::npos) << nomap.err;
    EXPECT_EQ(Lines(nomap.err), 1) << nomap.err;
    // A run's outputs replay as they are: cameras from the network.yaml beside its tracks.
    const Result run = test::RunPercept("demo --duration 1 --estimator oracle --out run --snapshots 0 --quiet", dir.path());
    ASSERT_EQ(run.code, 0) << run.err;
    ASSERT_TRUE(std::filesystem::exists(dir / "run/network.yaml"));
    const Result view = Percept("view --tracks " + (dir / "run/tracks.jsonl").string() + " --listen 127.0.0.1:0 --duration 0.5 --quiet");
    EXPECT_EQ(view.code, 0) << view.err;
    EXPECT_NE(view.err.find("4 camera(s)"), std::string::npos) << view.err;
}

// percept demo --view: the one-process run serves the viewer, goes at the recorded speed and,
// with --view-hold 0, ends with the run.
TEST(Cli, DemoWithTheViewerServesItAndRunsInRealTime) {
    test::TempDir dir;
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = test::RunPercept("demo --view --listen 127.0.0.1:0 --view-hold 0 --duration 2 --estimator oracle "
                                      "--out v --snapshots 0 --quiet",
                                      dir.path());
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("viewer: http://127.0.0.1:"), std::string::npos) << r.err;
    EXPECT_GE(took, 1.9) << "not at the recorded speed";
    EXPECT_TRUE(std::filesystem::exists(dir / "v/tracks.jsonl"));
    // An address that cannot be served is one line.
    const Result bad = test::RunPercept("demo --view --listen 127.0.0.1:99999 --duration 1 --out w --quiet", dir.path());
    EXPECT_EQ(bad.code, 1) << bad.err;
    EXPECT_NE(bad.err.find("port 99999 is over 65535"), std::string::npos) << bad.err;
}

TEST(Cli, TrainWritesAClassifierThatDetectLoads) {
    test::TempDir tmp;
    const std::string out = (tmp / "c.yaml").string();
    const Result r = Percept("train person-classifier --scenario office-4cam --duration 4 --step 1 --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("held-out samples: accuracy"), std::string::npos) << r.out;
    const Result rec = Percept("sim --scenario office-4cam --duration 0.3 --quiet --no-labels --out " + (tmp / "rec").string());
    ASSERT_EQ(rec.code, 0);
    const Result d = Percept("detect --recording " + (tmp / "rec").string() + " --classifier " + out);
    ASSERT_EQ(d.code, 0) << d.err;
    EXPECT_NE(d.out.find("office-4cam"), std::string::npos) << d.out;  // its provenance
    // Real people-free images as negatives: a rendered frame stands in for one here (the
    // mechanics: its sliding boxes are added, hard negatives mined, the provenance says so).
    const std::string photo = (tmp / "rec" / "cam1" / "color" / "000000.jpg").string();
    const Result real = Percept("train person-classifier --scenario office-4cam --duration 2 --step 1 --real-negatives " +
                                photo + " --hard-negative-score -1e9 --out " + (tmp / "r.yaml").string());
    ASSERT_EQ(real.code, 0) << real.err;
    EXPECT_NE(real.out.find("negatives from 1 real images"), std::string::npos) << real.out;
    EXPECT_NE(real.out.find("hard-negative mining: "), std::string::npos) << real.out;
    if (!nn::TryFindModelFile(nn::kMoveNetModel).empty()) {  // real positives: MoveNet boxes the people
        const Result pos = Percept("train person-classifier --scenario office-4cam --duration 2 --step 1 "
                                   "--real-positives " + (tmp / "rec" / "cam1" / "color").string() + " --real-positive-copies 2 --out " +
                                   (tmp / "p.yaml").string());
        ASSERT_EQ(pos.code, 0) << pos.err;
        EXPECT_NE(pos.out.find("color: "), std::string::npos) << pos.out;  // the folder's count line
        EXPECT_NE(pos.out.find("real positives (mirrors included)"), std::string::npos) << pos.out;
    }
    const Result bad = Percept("train person-classifier --scenario office-4cam --duration 2 --real-negatives " + out +
                               " --out " + (tmp / "x.yaml").string());
    EXPECT_EQ(bad.code, 1);  // a classifier file is not an image
    EXPECT_NE(bad.err.find("c.yaml"), std::string::npos) << bad.err;
    EXPECT_EQ(Percept("train person-classifier --scenario dark-2cam --duration 2 --out " + out).code, 1);  // no color
    EXPECT_EQ(Percept("train").code, 2);
    // eval person-classifier: a folder without annotated sets is an error naming it.
    const Result none = Percept("eval person-classifier --data " + tmp.path().string());
    EXPECT_EQ(none.code, 1);
    EXPECT_NE(none.err.find("holds no folder with a COCO-style .json"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

// A user's own segmented clusters: the four real lying bodies are fallen, and a bad file is one
// clear error.
TEST(Cli, FallClassifyScoresSegmentedClusters) {
    if (nn::TryFindModelFile("percept/fall_patch_svm.yaml").empty()) GTEST_SKIP() << "shipped fall models not found";
    test::TempDir tmp;
    test::WriteText(tmp / "bad.pcd", "not a cloud\n");
    const Result bad = Percept("fall classify " + (tmp / "bad.pcd").string());
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("bad.pcd"), std::string::npos) << bad.err;
    EXPECT_EQ(Percept("fall classify").code, 2);
    PERCEPT_REQUIRE_DATA(dir, "fallen_person_pcd");
    std::string files;
    for (const char* f : {"fallen_person_0000.pcd", "fallen_person_0003.pcd", "fallen_person_0113.pcd", "fallen_person_0216.pcd"})
        files += " " + (dir / f).string();
    const Result r = Percept("fall classify" + files);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(Lines(r.out), 4) << r.out;
    std::size_t fallen = 0;
    for (std::size_t at = r.out.find(": FALLEN;"); at != std::string::npos; at = r.out.find(": FALLEN;", at + 1)) ++fallen;
    EXPECT_EQ(fallen, 4u) << r.out;
    const Result j = Percept("fall classify --json" + files);
    ASSERT_EQ(j.code, 0) << j.err;
    EXPECT_NE(j.out.find("\"best_score\""), std::string::npos);
}

// --frame-step counts each camera's own frames: in a recording of four interleaved cameras,
// every camera is processed (the step once counted across cameras and skipped two of them).
TEST(Cli, FallRecordingFrameStepProcessesEveryCamera) {
    if (nn::TryFindModelFile("percept/fall_patch_svm.yaml").empty()) GTEST_SKIP() << "shipped fall models not found";
    test::TempDir tmp;
    const std::string rec = (tmp / "rec").string();
    ASSERT_EQ(Percept("sim --scenario office-4cam --duration 0.5 --quiet --no-labels --out " + rec).code, 0);
    const std::string json = (tmp / "rec.json").string();
    const Result r = Percept("fall --recording " + rec + " --frame-step 2 --out " + json);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("(4 cameras)"), std::string::npos) << r.out;
    const std::string j = test::ReadText(json);
    for (const char* cam : {"\"cam0\"", "\"cam1\"", "\"cam2\"", "\"cam3\""}) EXPECT_NE(j.find(cam), std::string::npos) << j;
}

TEST(Cli, FallTrainWritesModelsThatFallLoadsAndAShortPatrolReportsTheFirstPerson) {
    test::TempDir tmp;
    for (const char* sub : {"fall --help", "fall train --help", "fall eval --help"}) {
        const Result h = Percept(sub);
        EXPECT_EQ(h.code, 0) << sub;
        EXPECT_GT(h.out.size(), 100u) << sub;
        EXPECT_NE(h.out.find("--box-centre"), std::string::npos) << sub;
    }
    EXPECT_NE(Percept("fall eval --help").out.find("--test-seed"), std::string::npos);
    const std::string models = (tmp / "m").string();
    const Result t = Percept("fall train --scenes 2 --views 3 --no-grid-search --out-dir " + models);
    ASSERT_EQ(t.code, 0) << t.err;
    EXPECT_NE(t.out.find("classifier 2:"), std::string::npos) << t.out;
    for (const char* f : {"fall_patch_svm.yaml", "fall_cluster_svm.yaml", "fall_baseline_forest.yaml"})
        EXPECT_TRUE(std::filesystem::exists(tmp / "m" / f)) << f;
    // A model of the wrong kind in the patch model's place.
    std::filesystem::create_directories(tmp / "bad");
    std::filesystem::copy_file(tmp / "m/fall_cluster_svm.yaml", tmp / "bad/fall_patch_svm.yaml");
    std::filesystem::copy_file(tmp / "m/fall_cluster_svm.yaml", tmp / "bad/fall_cluster_svm.yaml");
    const Result bad = Percept("fall --duration 1 --models " + (tmp / "bad").string());
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.err.find("a 'cluster' model, but a 'patch' model is needed"), std::string::npos) << bad.err;
    EXPECT_EQ(Percept("fall --frame-step 0").code, 2);
    EXPECT_EQ(Percept("fall --stride 0").code, 2);
    EXPECT_EQ(Percept("fall eval --max-cluster-length -1 --out x.md").code, 2);
    EXPECT_EQ(Percept("fall eval --test-seed 0 --out x.md").code, 2);
    const Result overlap = Percept("fall eval --test-seed 50 --out x.md");  // training uses seeds 1..60
    EXPECT_EQ(overlap.code, 1);
    EXPECT_NE(overlap.err.find("overlap"), std::string::npos) << overlap.err;
    // The shipped models on the first 12 s of home-patrol: ben (lying 5 m ahead) is reported,
    // nothing is reported twice or falsely.
    if (nn::TryFindModelFile("percept/fall_patch_svm.yaml").empty()) GTEST_SKIP() << "shipped fall models not found";
    const std::string json = (tmp / "patrol.json").string();
    const Result p = Percept("fall --duration 12 --out " + json);
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_NE(p.out.find("of 4 lying people reported once, 0 more than once, 0 false positives"), std::string::npos)
        << p.out;
    EXPECT_EQ(p.out.find(" 0 of 4 lying people"), std::string::npos) << p.out;
    EXPECT_NE(test::ReadText(json).find("\"found_once\""), std::string::npos);
    // A recording of the robot (its map included) goes through the same stages.
    const std::string rec = (tmp / "rec").string();
    ASSERT_EQ(Percept("sim --scenario home-patrol --duration 3 --quiet --no-labels --out " + rec).code, 0);
    const Result r = Percept("fall --recording " + rec + " --out " + (tmp / "rec.json").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(rec + ": 23 frames processed of 45 read (1 cameras)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("fallen people reported: 1"), std::string::npos) << r.out;  // ben, 5 m ahead
    EXPECT_NE(test::ReadText(tmp / "rec.json").find("\"map_rejected\""), std::string::npos);
}

TEST(Cli, FacesGalleryEnrolsIdentifiesNamesAndForgetsAndRefusesBadInput) {
    PERCEPT_REQUIRE_DATA(dir, "faces_bbt_dev");
    if (nn::TryFindModelFile("face-api/face_recognition_model-weights_manifest.json").empty() ||
        !std::filesystem::exists("/usr/share/dlib/shape_predictor_68_face_landmarks.dat"))
        GTEST_SKIP() << "face models not found: run scripts/setup.sh and scripts/fetch-models.sh";
    test::TempDir tmp;
    const std::string db = (tmp / "people.db").string(), img = (dir / "images").string();
    ASSERT_EQ(Percept("faces enroll --gallery " + db + " --name Sheldon " + img + "/sheldon/sheldon1.png " + img +
                      "/sheldon/sheldon2.png").code, 0);
    ASSERT_EQ(Percept("faces enroll --gallery " + db + " --name Penny " + img + "/penny/penny1.png").code, 0);
    // A group shot has six faces: refused, nothing enrolled.
    const Result group = Percept("faces enroll --gallery " + db + " --name Howard " + (dir / "images/bbt4.jpg").string());
    EXPECT_EQ(group.code, 1);
    EXPECT_NE(group.err.find("6 faces"), std::string::npos) << group.err;
    const Result list = Percept("faces list --json --gallery " + db);
    ASSERT_EQ(list.code, 0) << list.err;
    EXPECT_EQ(list.out.find("Howard"), std::string::npos);
    EXPECT_NE(list.out.find("Sheldon"), std::string::npos);
    const Result who = Percept("faces identify --gallery " + db + " " + img + "/sheldon/sheldon4.png " + img +
                               "/howard/howard1.png");
    ASSERT_EQ(who.code, 0) << who.err;
    EXPECT_NE(who.out.find("known: Sheldon"), std::string::npos) << who.out;
    EXPECT_NE(who.out.find("not in the gallery"), std::string::npos) << who.out;
    // Renaming: by name or id; a name taken by another person, or an unknown person, fails.
    EXPECT_EQ(Percept("faces name --gallery " + db + " penny Penelope").code, 0);
    EXPECT_NE(Percept("faces list --gallery " + db).out.find("Penelope"), std::string::npos);
    const Result taken = Percept("faces name --gallery " + db + " Penelope Sheldon");
    EXPECT_EQ(taken.code, 1);
    EXPECT_NE(taken.err.find("taken"), std::string::npos) << taken.err;
    EXPECT_EQ(Percept("faces name --gallery " + db + " 99 Nobody").code, 1);
    EXPECT_EQ(Percept("faces forget --gallery " + db + " sheldon").code, 0);
    EXPECT_EQ(Percept("faces forget --gallery " + db + " sheldon").code, 1);
    EXPECT_EQ(Percept("faces list --json --gallery " + db).out.find("Sheldon"), std::string::npos);
    // Not a gallery: one line naming the file.
    const std::string junk = (tmp / "junk.db").string();
    std::ofstream(junk) << "not a database at all, but long enough to look like a file header...";
    const Result bad = Percept("faces list --gallery " + junk);
    EXPECT_EQ(bad.code, 1);
    EXPECT_EQ(Lines(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find(junk), std::string::npos) << bad.err;
}

TEST(Cli, DemoWithDepthSkeletonsTracksPeopleInTheDark) {
    test::TempDir dir;
    const std::string config = std::string(PERCEPT_SOURCE_DIR) + "/config/skeleton-depth.yaml";
    const Result r = test::RunPercept("demo --scenario dark-2cam --duration 3 --snapshots 0 --out d --config " + config, dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("skeletons from depth (no 2D estimator)"), std::string::npos) << r.err;
    // A regression alarm, not a proof of accuracy: 67.4 mm was read off this very run (76.3 mm
    // without the master's fusion); without the node's facing hints it was 226 mm on 30 s
    // (docs/skeleton-depth.md).
    const auto at = r.out.find("MPJPE ");
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_LT(std::stod(r.out.substr(at + 6)), 150.0) << r.out;
    const std::string metrics = test::ReadText(dir / "d/metrics.json");
    EXPECT_NE(metrics.find("\"depth_skeletons\""), std::string::npos);
    EXPECT_EQ(metrics.find("\"depth_skeletons\": 0,"), std::string::npos) << "no depth skeleton was sent";
    // config/skeleton-depth.yaml fuses each person's points of both cameras at the master too.
    EXPECT_NE(metrics.find("\"fused_skeletons\""), std::string::npos) << metrics;
    EXPECT_EQ(metrics.find("\"fused_skeletons\": 0,"), std::string::npos) << "no fused skeleton";
    EXPECT_NE(test::ReadText(dir / "d/tracks.jsonl").find("\"left_knee\""), std::string::npos);
    // percept skeleton draws them on a recording's frame; a bad input is one line.
    ASSERT_EQ(test::RunPercept("sim --scenario dark-2cam --duration 0.5 --quiet --out rec", dir.path()).code, 0);
    const Result sk = test::RunPercept("skeleton --recording rec --frame 5 --out pics", dir.path());
    ASSERT_EQ(sk.code, 0) << sk.err;
    EXPECT_NE(sk.out.find("fused person"), std::string::npos) << sk.out;
    // The node's person classifier (IR here) keeps walls out: at most the 3 people.
    EXPECT_NE(sk.out.find("person classifier HOG"), std::string::npos) << sk.out;
    std::size_t people = 0;
    for (std::size_t at = sk.out.find("fused person at"); at != std::string::npos; at = sk.out.find("fused person at", at + 1)) ++people;
    EXPECT_GE(people, 1u);
    EXPECT_LE(people, 3u) << sk.out;
    const Result any = test::RunPercept("skeleton --recording rec --frame 5 --no-classifier --no-fuse --out pics2", dir.path());
    ASSERT_EQ(any.code, 0) << any.err;
    EXPECT_NE(any.out.find("person classifier none"), std::string::npos) << any.out;
    int fused = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "pics"))
        fused += e.path().filename().string().rfind("fused-person", 0) == 0 && std::filesystem::file_size(e.path()) > 1000;
    EXPECT_GE(fused, 1);
    const Result bad = test::RunPercept("skeleton --recording rec --forest rec/network.yaml --out pics", dir.path());
    EXPECT_EQ(bad.code, 1);
    EXPECT_EQ(Lines(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("not a percept body-part forest"), std::string::npos) << bad.err;
    EXPECT_EQ(test::RunPercept("skeleton --out pics", dir.path()).code, 2);
}

}  // namespace
}  // namespace percept
