#include "percept/io/Recording.hpp"
#include "percept/sim/Motion.hpp"
#include "percept/sim/Simulator.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace percept::sim {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios";

// Two people walking in a 5x4 m room, all within the sensors' range.
Scenario Small() {
    return ParseScenario(R"(scenario: small
seed: 9
duration_s: 3
room: {size: [5, 4], height: 2.8}
cameras:
  - {id: a, position: [0.2, 0.2, 2.4], look_at: [2.5, 2.0, 0.9]}
  - {id: b, position: [4.8, 3.8, 2.4], look_at: [2.5, 2.0, 0.9]}
people:
  - {id: 1, start: [1.5, 1.5], script: [{walk: [[3.5, 2.5], [2.0, 3.0]], speed_mps: 1.2}]}
  - {id: 2, start: [3.5, 1.2], script: [{gesture: 1.5}, {walk: [[1.5, 2.8]], speed_mps: 1.0}]}
)", "small.yaml");
}

Scenario Office(double duration = 2.0) {
    Scenario s = LoadScenario(kScenarios / "office-4cam.yaml");
    s.duration_s = duration;
    return s;
}

// Random walkers for long scenarios: planned in linear time per walker (a 10 h walk took 35 s,
// quadratic), and a crowd too large for the planner is refused at once, not parsed for hours.
TEST(Scenario, LongRandomWalksParseAndHugeCrowdsAreRefused) {
    const std::string room = "scenario: long\nseed: 3\nroom: {size: [8, 6], height: 3}\n"
                             "cameras:\n  - {id: c0, position: [0.3, 0.3, 2.5], look_at: [4, 3, 1]}\n";
    const Scenario one = ParseScenario(room + "duration_s: 36000\npeople:\n  - random: 1\n", "long.yaml");
    ASSERT_EQ(one.people.size(), 1u);
    EXPECT_GE(Motion(one.people[0].script).EndTime(), 36000.0);
    EXPECT_ERROR_CONTAINS(ParseScenario(room + "duration_s: 36000\npeople:\n  - random: 100\n", "crowd.yaml"),
                          "random-walk planner");
}

// A duration set after parsing (sim --duration 1e300) is checked by the simulator itself.
TEST(Simulator, RefusesAnAbsurdDurationSetAfterParsing) {
    Scenario s = LoadScenario(kScenarios / "office-4cam.yaml");
    for (double d : {1e300, -1.0, std::nan("")}) {
        s.duration_s = d;
        EXPECT_ERROR_CONTAINS(Simulator(s, SimOptions{}), "the duration must be in (0, 36000]");
    }
}

TEST(Scenarios, EveryShippedScenarioLoadsAndItsCamerasSeeTheScene) {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(kScenarios)) {
        Scenario s = LoadScenario(e.path());
        s.duration_s = std::min(s.duration_s, 1.0);
        const Simulator sim(std::move(s));
        EXPECT_GT(sim.FrameCount(), 0u) << e.path();
        ++n;
    }
    EXPECT_EQ(n, 9);
    const Scenario crowd = LoadScenario(kScenarios / "crowd-8cam.yaml");
    EXPECT_EQ(crowd.cameras.size(), 8u);
    EXPECT_EQ(crowd.people.size(), 12u);
    const Scenario dark = LoadScenario(kScenarios / "dark-2cam.yaml");
    EXPECT_FALSE(dark.cameras[0].color);
    const Scenario home = LoadScenario(kScenarios / "home-patrol.yaml");
    EXPECT_TRUE(home.robot.has_value());
    EXPECT_EQ(home.people.size(), 4u);
}

// People in the shipped scenarios never walk through each other (chests at least 0.3 m apart,
// sampled at 10 Hz): a scene where two bodies overlap is impossible and would score a tracker
// on a case no camera can resolve. Not yet checked: crowd-8cam (dense by design) and dark-2cam
// (its people still cross within 0.2 m; it belongs to the people-detection work).
TEST(Scenarios, PeopleNeverWalkThroughEachOther) {
    for (const char* name : {"office-4cam.yaml", "home-patrol.yaml", "single-person-2kinect1.yaml", "crowd-8cam.yaml",
                             "dark-2cam.yaml", "office-return.yaml", "fall-3cam.yaml", "solo-2kinect1.yaml"}) {
        const Simulator sim(LoadScenario(kScenarios / name));
        double closest = 1e9, when = 0;
        for (double t = 0; t <= sim.scenario().duration_s; t += 0.1) {
            const auto people = sim.TruthAt(t).people;
            for (std::size_t a = 0; a < people.size(); ++a)
                for (std::size_t b = a + 1; b < people.size(); ++b) {
                    const Joint3D& ca = people[a].skeleton[Joint::kChest];
                    const Joint3D& cb = people[b].skeleton[Joint::kChest];
                    if (!ca.valid || !cb.valid) continue;
                    const double d = (ca.position - cb.position).head<2>().norm();
                    if (d < closest) closest = d, when = t;

                }
        }
        EXPECT_GE(closest, 0.3) << name << ": two people " << closest << " m apart at t = " << when << " s";
    }
}

TEST(Simulator, GroundTruthJointsProjectOntoTheRenderedBody) {
    Simulator sim(Small());
    int visible = 0, agree = 0, labelled = 0;
    for (std::size_t c = 0; c < 2; ++c) {
        for (double t : {0.5, 1.0, 1.5}) {
            const SimFrame f = sim.Render(c, 0, t);
            for (const PersonProjection& p : f.truth.people) {
                for (const JointProjection& j : p.joints) {
                    if (j.state != JointProjection::kVisible) continue;
                    ++visible;
                    const int u = static_cast<int>(std::lround(j.pixel.x())), v = static_cast<int>(std::lround(j.pixel.y()));
                    const double d = f.frame.depth(u, v) * 0.001;
                    // The surface in front of a joint is within a body's half thickness.
                    if (d > 0 && d < j.depth_m + 0.02 && d > j.depth_m - 0.25) ++agree;
                    labelled += f.truth.parts(u, v) != 0 && f.truth.person_ids(u, v) != 0;
                }
            }
        }
    }
    EXPECT_GT(visible, 200);
    EXPECT_GT(agree, 0.9 * visible) << agree << " of " << visible;
    EXPECT_EQ(labelled, visible);
}

TEST(Simulator, LabelImagesAgreeWithTheSilhouettes) {
    Simulator sim(Small());
    const SimFrame f = sim.Render(0, 0, 1.0);
    std::size_t person = 0, with_depth = 0;
    for (std::size_t i = 0; i < f.truth.parts.size(); ++i) {
        const bool part = f.truth.parts.data()[i] != 0, id = f.truth.person_ids.data()[i] != 0;
        ASSERT_EQ(part, id) << i;
        EXPECT_LE(f.truth.parts.data()[i], kNumBodyParts);
        if (!id) continue;
        ++person;
        with_depth += f.frame.depth.data()[i] != 0;
    }
    ASSERT_GT(person, 500u);
    EXPECT_GT(with_depth, 0.97 * person);  // only dropouts and grazing silhouette edges differ
    // The box around each person's pixels matches the label image.
    for (const PersonProjection& p : f.truth.people) {
        if (p.pixels == 0) continue;
        int count = 0;
        for (int y = p.bbox[1]; y <= p.bbox[3]; ++y)
            for (int x = p.bbox[0]; x <= p.bbox[2]; ++x) count += f.truth.person_ids(x, y) != 0;
        EXPECT_GE(count, p.pixels);
    }
}

TEST(Simulator, SeededRunsAreBitForBitRepeatable) {
    Simulator a(Office()), b(Office());
    for (int i = 0; i < 6; ++i) {
        const auto fa = a.Next(), fb = b.Next();
        ASSERT_TRUE(fa && fb);
        EXPECT_EQ(fa->frame.camera_id, fb->frame.camera_id);
        EXPECT_EQ(fa->frame.stamp_ns, fb->frame.stamp_ns);
        EXPECT_EQ(fa->frame.depth, fb->frame.depth);
        EXPECT_EQ(fa->frame.ir, fb->frame.ir);
        EXPECT_EQ(fa->frame.color, fb->frame.color);
        EXPECT_EQ(fa->truth.parts, fb->truth.parts);
    }
    Scenario other = Office();
    other.seed += 1;
    Simulator c(std::move(other));
    EXPECT_NE(c.Render(0, 3, 1.0).frame.depth, a.Render(0, 3, 1.0).frame.depth);
}

TEST(Simulator, StreamsAreAsynchronousWithTheConfiguredRatesAndClocks) {
    Simulator sim(Office(2.0));
    std::map<std::string, std::vector<SimFrame>> frames;
    Stamp last_true = 0;
    while (auto f = sim.Next()) {
        EXPECT_GE(f->truth.true_ns, last_true);  // true capture order
        last_true = f->truth.true_ns;
        frames[f->frame.camera_id].push_back(std::move(*f));
    }
    ASSERT_EQ(frames.size(), 4u);
    const std::map<std::string, double> rate = {{"cam0", 30}, {"cam1", 30}, {"cam2", 25}, {"cam3", 30}};
    const std::map<std::string, double> offset_ms = {{"cam0", 2.0}, {"cam1", -3.5}, {"cam2", 1.0}, {"cam3", -0.5}};
    for (const auto& [id, list] : frames) {
        const double span = ToSeconds(list.back().truth.true_ns - list.front().truth.true_ns);
        const double steps = static_cast<double>(list.back().frame.index - list.front().frame.index);
        EXPECT_NEAR(steps / span, rate.at(id), 0.02 * rate.at(id)) << id;
        for (const SimFrame& f : list) {
            EXPECT_NEAR(ToSeconds(f.frame.stamp_ns - f.truth.true_ns) * 1e3, offset_ms.at(id), 1e-6);
        }
    }
    // Phases differ: the cameras do not capture together.
    EXPECT_NE(frames["cam0"][0].truth.true_ns, frames["cam1"][0].truth.true_ns);
}

TEST(Simulator, DroppedFramesLeaveGapsInTheFrameNumbers) {
    Scenario s = Office(10.0);
    s.cameras[0].drop_rate = 0.3;
    s.people.clear();
    const Simulator sim(std::move(s));
    // 10 s at 30 Hz for cam0 with 30 % dropped, 300 for cam1; the others at their rates.
    const double expected = 0.7 * 300 + 300 + 250 + 0.98 * 300;
    EXPECT_NEAR(static_cast<double>(sim.FrameCount()), expected, 40);
}

// A known box seen by two cameras: both reconstruct the same world geometry.
TEST(Simulator, ABoxSeenFromTwoCamerasReconstructsToTheSameGeometry) {
    const char* text = R"(scenario: box-2cam
seed: 3
duration_s: 1
room: {size: [6, 6], height: 3}
furniture:
  - {type: box, position: [3.0, 3.0], size: [1.0, 0.6, 0.8], yaw_deg: 20}
cameras:
  - {id: a, position: [0.3, 0.3, 2.2], look_at: [3, 3, 0.4]}
  - {id: b, position: [5.7, 1.0, 2.0], look_at: [3, 3, 0.4]}
)";
    Simulator sim(ParseScenario(text, "box.yaml"));
    const Eigen::Matrix3d R = Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d centre(3.0, 3.0, 0.4), half(0.5, 0.3, 0.4);
    std::vector<Eigen::Vector3d> top_centroid;
    for (std::size_t c = 0; c < 2; ++c) {
        const SimFrame f = sim.Render(c, 0, 0.5);
        const Intrinsics& K = *f.frame.camera->depth;
        Eigen::Vector3d top = Eigen::Vector3d::Zero();
        double top_area = 0;
        int n_top = 0, n_box = 0, n_off = 0;
        for (int y = 0; y < K.height(); ++y) {
            for (int x = 0; x < K.width(); ++x) {
                const std::uint16_t d = f.frame.depth(x, y);
                if (d == 0) continue;
                const Eigen::Vector3d p = f.frame.T_world_cam * K.Unproject({x, y}, d * 0.001);
                const Eigen::Vector3d l = R.transpose() * (p - centre);
                if (p.z() < 0.05 || (l.cwiseAbs() - half).maxCoeff() > 0.05) continue;  // not the box
                ++n_box;
                // Distance to the box surface.
                const Eigen::Vector3d q = l.cwiseAbs() - half;
                const double dist = q.maxCoeff() < 0 ? -q.maxCoeff() : q.cwiseMax(0.0).norm();
                if (dist > 0.02) ++n_off;
                if (std::abs(l.z() - half.z()) < 0.02 && std::abs(l.x()) < 0.4 && std::abs(l.y()) < 0.2) {
                    // Weight by the floor area a pixel covers, so that the nearer, denser part of
                    // the face does not pull the centroid towards the camera.
                    const Eigen::Vector3d ray = (p - f.frame.T_world_cam.translation()).normalized();
                    const double area = std::pow(d * 0.001, 2) / std::abs(ray.z());
                    top += area * p;
                    top_area += area;
                    ++n_top;
                }
            }
        }
        ASSERT_GT(n_top, 100) << c;
        EXPECT_LT(n_off, 0.05 * n_box) << c;  // flying pixels only
        top_centroid.push_back(top / top_area);
        EXPECT_NEAR(top_centroid.back().z(), 0.8, 0.005) << c;
    }
    EXPECT_LT((top_centroid[0] - top_centroid[1]).head<2>().norm(), 0.01);
    EXPECT_LT((top_centroid[0].head<2>() - centre.head<2>()).norm(), 0.01);
}

TEST(Simulator, RobotCameraFollowsThePatrolAndOdometryDrifts) {
    Scenario s = LoadScenario(kScenarios / "home-patrol.yaml");
    s.duration_s = 20;
    Simulator sim(std::move(s));
    // The lying people are where the scenario puts them, and fallen.
    const GroundTruthFrame truth = sim.TruthAt(10.0);
    ASSERT_EQ(truth.people.size(), 4u);
    for (const PersonTruth& p : truth.people) {
        EXPECT_TRUE(p.fallen) << p.name;
        for (const Joint3D& j : p.skeleton.joints) EXPECT_LT(j.position.z(), 0.6) << p.name;
        EXPECT_LT((p.skeleton[Joint::kChest].position.head<2>() - p.position.head<2>()).norm(), 0.8) << p.name;
    }
    EXPECT_LT((truth.people[0].position.head<2>() - Eigen::Vector2d(1.8, 1.8)).norm(), 0.61);
    const Isometry3d start = sim.RobotPose(0.0);
    EXPECT_LT((start.translation().head<2>() - Eigen::Vector2d(3.8, 1.2)).norm(), 1e-9);
    const Isometry3d later = sim.RobotPose(15.0);
    EXPECT_GT(TranslationDistance(start, later), 1.0);
    EXPECT_GT(TranslationDistance(later, sim.RobotPose(15.0, true)), 1e-3);  // drift
    EXPECT_LT(TranslationDistance(later, sim.RobotPose(15.0, true)), 0.1);
    const SimFrame f = sim.Render(0, 0, 15.0);
    EXPECT_TRUE(f.frame.T_world_cam.isApprox(sim.RobotPose(15.0) * LookAt({0.1, 0, 1.1}, {2.0, 0, 0.1}), 1e-9));
}

TEST(Simulator, WritesARecordingTheReaderReads) {
    test::TempDir dir;
    Simulator sim(Office(0.5));
    const auto stats = sim.WriteRecording(dir / "rec", {}, 2);
    EXPECT_EQ(stats.frames, sim.FrameCount());
    io::RecordingReader r(dir / "rec");
    EXPECT_EQ(r.FrameCount(), sim.FrameCount());
    EXPECT_EQ(r.network().cameras.size(), 4u);
    ASSERT_TRUE(r.HasGroundTruth());
    const auto truth = r.ReadGroundTruth();
    EXPECT_EQ(truth.size(), 15u);  // 0.5 s at 30 Hz
    EXPECT_EQ(truth[0].people.size(), 3u);
    EXPECT_EQ(truth[0].people[0].skeleton.CountValid(), kNumJoints);
    ASSERT_TRUE(r.HasMap());
    const auto cam_truth = r.ReadCameraTruth("cam2");
    EXPECT_EQ(cam_truth.size(), r.FrameCount("cam2"));
    const auto labels = r.ReadCameraLabels("cam2", cam_truth[0].index);
    EXPECT_EQ(labels.parts.width(), 512);
    // Frames read back equal the frames rendered directly.
    const auto f = r.Next();
    ASSERT_TRUE(f);
    const auto& idx = r.Index(f->camera_id);
    EXPECT_EQ(idx.front().index, f->index);
    EXPECT_EQ(f->depth.width(), 512);
    EXPECT_FALSE(f->ir.empty());
    EXPECT_FALSE(f->color.empty());
}

TEST(Simulator, TheMapShowsFurnitureAndFreeFloor) {
    const Scenario s = Office();
    const OccupancyGrid map = s.scene.Map();
    EXPECT_EQ(*map.OccupancyAt({5.6, 4.6}), 1.0);   // the table top
    EXPECT_EQ(*map.OccupancyAt({0.35, 3.0}), 1.0);  // the cabinet
    EXPECT_EQ(*map.OccupancyAt({3.5, 2.0}), 0.0);   // open floor
    EXPECT_EQ(*map.OccupancyAt({-0.05, 2.0}), 1.0); // a wall
    EXPECT_FALSE(map.OccupancyAt({-0.4, 2.0}).has_value());  // outside: unknown
}

std::string WithLine(const std::string& base, const std::string& from, const std::string& to) {
    std::string s = base;
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return s.replace(pos, from.size(), to);
}

TEST(Scenarios, BadFilesNameTheLine) {
    const std::string good = R"(scenario: t
duration_s: 2
room: {size: [6, 5], height: 3}
furniture:
  - {type: table, position: [4, 4], size: [1.2, 0.8, 0.75]}
cameras:
  - {id: a, position: [0.2, 0.2, 2.5], look_at: [3, 2.5, 0.9]}
people:
  - id: 1
    start: [1, 1]
    script:
      - {walk: [[3, 1], [3, 2]], speed_mps: 1.0}
      - {fall: back}
      - {lie: 3}
)";
    EXPECT_NO_THROW(ParseScenario(good, "t.yaml"));
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "duration_s", "duraton_s"), "t.yaml"), "t.yaml:2: unknown key 'duraton_s'");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "look_at: [3", "look_att: [3"), "t.yaml"), "t.yaml:7: unknown key 'look_att' in cameras[0]");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "[[3, 1], [3, 2]]", "[[3, 1], [4, 4]]"), "t.yaml"),
                          "t.yaml:12: people[0].script[0].walk: waypoint (4, 4) is inside furniture");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "[[3, 1], [3, 2]]", "[[3, 1], [9, 2]]"), "t.yaml"), "is outside the room");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "fall: back", "fall: upside-down"), "t.yaml"),
                          "t.yaml:13: people[0].script[1].fall: unknown lying pose 'upside-down'");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "start: [1, 1]", "start: [1, 1]\n    height_m: 3.1"), "t.yaml"),
                          "3.1 m is not a plausible human height");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "- {lie: 3}", "- {lie: 3}\n      - {walk: [[1, 1]]}"), "t.yaml"),
                          "cannot walk");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "- {fall: back}\n      - {lie: 3}", "- {lie: 3}"), "t.yaml"),
                          "'lie' must follow a fall");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "position: [0.2, 0.2, 2.5]", "position: [-2, 0.2, 2.5]"), "t.yaml"),
                          "t.yaml:7: cameras[0].position: the camera (-2, 0.2, 2.5) is outside the room");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "{id: a,", "{id: a, sensor: kinect9,"), "t.yaml"), "unknown sensor 'kinect9'");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "type: table", "type: piano"), "t.yaml"), "t.yaml:5: furniture[0].type: unknown furniture 'piano'");
    EXPECT_ERROR_CONTAINS(ParseScenario(WithLine(good, "{walk: [[3, 1], [3, 2]], speed_mps: 1.0}", "{walk: [[3, 1]], stand: 2}"), "t.yaml"),
                          "must have exactly one of");
    // A camera looking at a wall half a metre away sees nothing within its range.
    const std::string blind = WithLine(good, "position: [0.2, 0.2, 2.5], look_at: [3, 2.5, 0.9]",
                                       "position: [0.3, 2.5, 1.5], look_at: [-1, 2.5, 1.5]");
    EXPECT_ERROR_CONTAINS(Simulator(ParseScenario(blind, "t.yaml")), "t.yaml:7: cameras[0]: camera 'a' sees nothing within its");
    EXPECT_ERROR_CONTAINS(LoadScenario("/nonexistent.yaml"), "/nonexistent.yaml: cannot open");
    EXPECT_ERROR_CONTAINS(ParseScenario("scenario: [", "broken.yaml"), "broken.yaml:");
}

}  // namespace
}  // namespace percept::sim
