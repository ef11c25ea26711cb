#pragma once
/// Data for the fallen-person detector: generated lying-pose scenes (two room families, the
/// simulated counterparts of the seed's two labs), frames rendered from robot-like viewpoints
/// (Kinect v2 at 1.1 m looking 28° down, as on home-patrol's robot), segmented into patches
/// and labelled from the simulator's person-label images.
#include "percept/fall/Baseline.hpp"
#include "percept/fall/FallDetector.hpp"
#include "percept/sim/Scenario.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace percept::train {

/// kOpen: large rooms (7-11 x 6-9 m) with a few pieces of furniture and little clutter
/// (the seed's Lab A); kCluttered: small furnished rooms (4.5-7 x 4-6 m) with a sofa, glass, and
/// many small objects: bags, pet-sized blobs, clothes on the floor, a rolled carpet (Lab B);
/// kNegatives: rooms of any size full of furniture and small objects and nobody in them, extra
/// negatives for training (the seed adds NYU Depth v2 frames for this).
enum class SceneFamily { kOpen, kCluttered, kNegatives };
std::string ToString(SceneFamily f);
bool ParseSceneFamily(const std::string& s, SceneFamily& out);

/// A scenario of 1-3 people lying in random poses next to furniture, 0-1 people standing, and
/// `views` fixed cameras at robot-like poses around them. Deterministic in (family, seed).
sim::Scenario LyingScene(SceneFamily family, std::uint64_t seed, int views = 5);

/// A person lying in one frame's view.
struct LyingTruth {
    std::int64_t id = -1;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< floor frame: the pelvis on the floor
    std::size_t points = 0;  ///< of the frame's segmented points that are this person's
};

/// One segmented frame with its labels.
struct FallFrame {
    std::string scene;
    fall::FallResult segmented;  ///< patches, points and their pixels (keep_pixels)
    std::vector<int> point_person;    ///< per segmented point: lying person's index in `lying`, or -1
    std::vector<int> patch_label;     ///< 1 lying person, 0 not, -1 ambiguous (10-50 %)
    std::vector<LyingTruth> lying;    ///< lying people seen (min_pixels)
    std::vector<Eigen::Vector3d> lying_unseen;  ///< the other lying people (neither hit nor miss)
    Isometry3d T_map_floor = Isometry3d::Identity();  ///< floor frame to the map (world)
};

struct FallDataConfig {
    int views = 5;
    double render_time_s = 4.0;      ///< after the falls (1.2 s) have ended
    /// A lying person whose segmented points stand for fewer full-resolution pixels (points x
    /// stride^2; a fully seen body 4 m away covers ~4,000) is not "seen": neither a hit nor a
    /// miss. 600: 150 points at stride 2, 67 at stride 3.
    std::size_t min_pixels = 600;
    fall::FallDetectorConfig detector;
};

/// Renders and segments the scenes of `family` with seeds [first_seed, first_seed + count).
std::vector<FallFrame> MakeFallFrames(SceneFamily family, std::uint64_t first_seed, int count,
                                      const FallDataConfig& config,
                                      const std::function<void(const std::string&)>& progress = {});

/// Labels a set of points by the lying people they belong to: the majority person's index in
/// frame.lying and the fraction of points that are theirs (0 and -1 when none).
std::pair<int, double> MajorityPerson(const FallFrame& frame, const std::vector<std::size_t>& points);

}  // namespace percept::train
