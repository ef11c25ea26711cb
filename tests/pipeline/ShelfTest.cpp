// The Shelf benchmark: its reader on exact hand-made files and broken ones, the head rule, the
// OpenPose grouping stage on given candidates, and a stretch of the real benchmark.
#include "TestSupport.hpp"

#include "percept/eval/Shelf.hpp"
#include "percept/pose/OpenPose.hpp"

#include <fmt/format.h>

#include <sstream>

namespace percept::test {
namespace {

// One BODY_25 frame: every part with the given candidates, every limb matrix filled by `score`.
std::string Body25Frame(const std::vector<std::vector<std::array<double, 3>>>& parts,
                        const std::function<double(int, int, std::size_t, std::size_t)>& score) {
    static const int limbs[26][2] = {{1, 8},   {9, 10},  {10, 11}, {8, 9},   {8, 12},  {12, 13}, {13, 14},
                                     {1, 2},   {2, 3},   {3, 4},   {2, 17},  {1, 5},   {5, 6},   {6, 7},
                                     {5, 18},  {1, 0},   {0, 15},  {0, 16},  {15, 17}, {16, 18}, {14, 19},
                                     {19, 20}, {14, 21}, {11, 22}, {22, 23}, {11, 24}};
    std::ostringstream s;
    for (int p = 0; p < 25; ++p) {
        const auto& c = parts[static_cast<std::size_t>(p)];
        s << c.size() << "\n";
        for (int k = 0; k < 3; ++k) {
            for (const auto& v : c) s << v[static_cast<std::size_t>(k)] << " ";
            s << "\n";
        }
    }
    for (const auto& l : limbs) {
        const auto na = parts[static_cast<std::size_t>(l[0])].size(), nb = parts[static_cast<std::size_t>(l[1])].size();
        for (std::size_t i = 0; i < na; ++i)
            for (std::size_t j = 0; j < nb; ++j) s << score(l[0], l[1], i, j) << " ";
        s << "\n";
    }
    return s.str();
}

// Two people: candidate i of every part belongs to person i; limbs score 0.9 within a person,
// 0.1 across.
std::string TwoPeopleFrame() {
    std::vector<std::vector<std::array<double, 3>>> parts(25);
    for (int p = 0; p < 25; ++p)
        for (int i = 0; i < 2; ++i) parts[static_cast<std::size_t>(p)].push_back({0.2 + 0.5 * i + 0.005 * p, 0.1 + 0.03 * p, 0.8});
    return Body25Frame(parts, [](int, int, std::size_t i, std::size_t j) { return i == j ? 0.9 : 0.1; });
}

void WriteSmallShelf(const TempDir& dir, const std::string& detection) {
    std::filesystem::create_directories(dir / "detection");
    WriteText(dir / "calibration.json",
              R"({"0": {"K": [1000, 0, 515.5, 0, 1000, 387.5, 0, 0, 1], "RT": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 5],
                 "imgSize": [1032, 776]}})");
    WriteText(dir / "detection" / "0.txt", detection);
    std::string gt = "15 1\n1\n0\n";
    for (int r = 0; r < 4; ++r) {
        for (int j = 0; j < 15; ++j) gt += r < 3 ? fmt::format("{} ", 0.1 * j) : "1 ";
        gt += "\n";
    }
    WriteText(dir / "gt.txt", gt);
}

TEST(AssembleOpenPose, GroupsGivenCandidatesByTheirLimbScores) {
    TempDir dir;
    WriteSmallShelf(dir, "4 1\n" + TwoPeopleFrame());
    const eval::ShelfData d = eval::LoadShelf(dir.path());
    ASSERT_EQ(d.detections.size(), 1u);
    ASSERT_EQ(d.detections[0].size(), 1u);
    // Normalized x, y -> pixels: value * (size - 1).
    EXPECT_NEAR(d.detections[0][0].parts[0][1].pixel.x(), 0.7 * 1031, 1e-9);
    EXPECT_NEAR(d.detections[0][0].parts[3][0].pixel.y(), 0.19 * 775, 1e-9);
    const auto people = pose::AssembleOpenPose(d.detections[0][0], pose::Body25Layout(), {});
    ASSERT_EQ(people.size(), 2u);
    for (const Skeleton2D& s : people) {
        EXPECT_EQ(s.CountValid(), kNumJoints);
        // Every joint of one person from the same column of candidates.
        const bool left = s[Joint::kNose].pixel.x() < 500;
        for (int j = 0; j < kNumCocoJoints; ++j) EXPECT_EQ(s.joints[j].pixel.x() < 500, left) << j;
    }
    // A pose with the limb scores zeroed is no pose.
    pose::PartCandidates none = d.detections[0][0];
    for (auto& m : none.limb_scores) std::fill(m.begin(), m.end(), 0.f);
    EXPECT_TRUE(pose::AssembleOpenPose(none, pose::Body25Layout(), {}).empty());
    none.limb_scores.pop_back();
    EXPECT_ERROR_CONTAINS(pose::AssembleOpenPose(none, pose::Body25Layout(), {}), "limb score matrices");
    // The truth: one actor, 15 joints, exact.
    ASSERT_EQ(d.truth[0].size(), 1u);
    EXPECT_EQ(d.truth[0][0].id, 0);
    EXPECT_NEAR(d.truth[0][0].joints[14].z(), 1.4, 1e-12);
    // RT maps world to camera: the camera sits at z = -5 in the world.
    EXPECT_NEAR(d.network.cameras[0].T_world_cam.translation().z(), -5.0, 1e-12);
    EXPECT_FALSE(d.network.cameras[0].has_depth);
}

TEST(Shelf, BrokenFilesAreClearErrors) {
    TempDir dir;
    WriteSmallShelf(dir, "4 1\n" + TwoPeopleFrame());
    const std::string good = ReadText(dir / "detection" / "0.txt");
    WriteText(dir / "detection" / "0.txt", good.substr(0, good.size() / 2));
    EXPECT_ERROR_CONTAINS(eval::LoadShelf(dir.path()), "expected a number");
    WriteText(dir / "detection" / "0.txt", "3 1\n" + TwoPeopleFrame());
    EXPECT_ERROR_CONTAINS(eval::LoadShelf(dir.path()), "not BODY_25");
    WriteText(dir / "detection" / "0.txt", "4 1\n-2\n");
    EXPECT_ERROR_CONTAINS(eval::LoadShelf(dir.path()), "candidate count");
    WriteText(dir / "detection" / "0.txt", "4 1\n" + TwoPeopleFrame() + " 7");
    EXPECT_ERROR_CONTAINS(eval::LoadShelf(dir.path()), "unexpected data");
    WriteText(dir / "detection" / "0.txt", "4 2\n" + TwoPeopleFrame() + TwoPeopleFrame());
    EXPECT_ERROR_CONTAINS(eval::LoadShelf(dir.path()), "1 frames of truth for 2 frames");
    WriteText(dir / "detection" / "0.txt", good);
    WriteText(dir / "calibration.json", R"({"0": {"K": [1, 2], "RT": [], "imgSize": [1, 1]}})");
    EXPECT_ERROR_CONTAINS(eval::LoadShelf(dir.path()), "K needs 9 values");
    WriteText(dir / "calibration.json", "{");
    EXPECT_ERROR_CONTAINS(eval::LoadShelf(dir.path()), "calibration.json");
    EXPECT_ERROR_CONTAINS(eval::LoadShelf(dir / "nothing"), "is not a folder");
}

TEST(Shelf, HeadAndPelvisComeFromShouldersEarsAndHips) {
    Skeleton3D s;
    auto set = [&](Joint j, Eigen::Vector3d p) {
        s[j].position = p;
        s[j].valid = true;
    };
    set(Joint::kLeftShoulder, {0.2, 0, 1.4});
    set(Joint::kRightShoulder, {-0.2, 0, 1.4});
    set(Joint::kLeftEar, {0.08, 0, 1.6});
    set(Joint::kRightEar, {-0.08, 0, 1.6});
    set(Joint::kLeftHip, {0.1, 0, 0.9});
    set(Joint::kRightHip, {-0.1, 0, 0.9});
    const auto j = eval::ShelfJointsFromSkeleton(s);
    ASSERT_TRUE(j[12] && j[13] && j[14]);
    EXPECT_TRUE(j[12]->isApprox(Eigen::Vector3d(0, 0, 1.5)));   // halfway chest -> ears
    EXPECT_TRUE(j[13]->isApprox(Eigen::Vector3d(0, 0, 1.7)));   // ears + half of that again
    EXPECT_TRUE(j[14]->isApprox(Eigen::Vector3d(0, 0, 0.9)));
    EXPECT_TRUE(j[8]->isApprox(Eigen::Vector3d(-0.2, 0, 1.4))); // right shoulder
    EXPECT_FALSE(j[0]);                                          // no ankle
    // 4D Association's rule: the same bottom, the top 14.5 cm up and 12.5 cm forward; this
    // person's right shoulder is at -x, so it faces -y.
    const auto f = eval::ShelfJointsFromSkeleton(s, eval::ShelfHeadRule::kFourDAssociation);
    ASSERT_TRUE(f[12] && f[13]);
    EXPECT_TRUE(f[12]->isApprox(Eigen::Vector3d(0, 0, 1.5)));
    EXPECT_TRUE(f[13]->isApprox(Eigen::Vector3d(0, -0.125, 1.645)));
    s[Joint::kLeftHip].valid = false;  // no pelvis: no facing direction, no top
    EXPECT_FALSE(eval::ShelfJointsFromSkeleton(s, eval::ShelfHeadRule::kFourDAssociation)[13]);
    s[Joint::kLeftEar].valid = false;
    EXPECT_FALSE(eval::ShelfJointsFromSkeleton(s)[13]);          // no ears, no eyes: no head
}

// The first 100 frames of the real benchmark. The floor is a regression alarm set below the
// measured value (docs/results-shelf.md), not a target.
TEST(Shelf, RealBenchmarkStretchScoresAboveItsFloor) {
    PERCEPT_REQUIRE_DATA(dir, "shelf_4dassoc");
    const eval::ShelfData d = eval::LoadShelf(dir);
    ASSERT_EQ(d.network.cameras.size(), 5u);
    ASSERT_EQ(d.detections.size(), 301u);
    eval::ShelfConfig c;
    c.frame_count = 100;
    const eval::ShelfResult r = eval::RunShelf(d, c);
    EXPECT_EQ(r.frames, 100u);
    EXPECT_EQ(r.master.instants_triangulated, 100u);  // each instant triangulated once
    EXPECT_GT(r.PcpAverage(), 85.0);
    EXPECT_GT(r.four_d_protocol.Average(), 85.0);
    EXPECT_LT(r.mpjpe_m.mean, 0.10);
}

// The real detector's behaviour on Shelf, the source of config/oracle-shelf.yaml: its numbers
// must stay those the file holds (regenerate both together).
TEST(Shelf, DetectorBehaviourIsWhatTheCalibratedOracleHolds) {
    PERCEPT_REQUIRE_DATA(dir, "shelf_4dassoc");
    const eval::DetectorBehaviour b = eval::MeasureShelfDetector(eval::LoadShelf(dir));
    EXPECT_GT(b.actor_views, 2000u);
    const std::string yaml = eval::DetectorBehaviourOracleYaml(b);
    const std::string shipped = ReadText(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/oracle-shelf.yaml");
    std::istringstream lines(yaml);
    for (std::string line; std::getline(lines, line);)
        if (line != "oracle:") {
            EXPECT_NE(shipped.find(line), std::string::npos) << "config/oracle-shelf.yaml lacks: " << line;
        }
    for (int j = 0; j < 12; ++j) {
        EXPECT_GT(b.sigma_rel[j], 0.005) << j;  // a real detector: not the 2 px oracle
        EXPECT_LT(b.sigma_rel[j], 0.08) << j;
    }
}

}  // namespace
}  // namespace percept::test
