#pragma once
/// Scripted motions: a person's timeline of actions, evaluated at any time into a body pose.

#include "percept/sim/Body.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace percept::sim {

/// How a person lies after a fall.
enum class LyingPose { kBack, kFront, kSide, kCurled, kSpread };
/// "back", "front", "side", "curled", "spread".
bool ParseLyingPose(const std::string& name, LyingPose& out);
std::string_view LyingPoseName(LyingPose pose);

/// One step of a script. Durations in seconds, positions on the floor (world x, y in metres).
struct Action {
    enum class Kind { kWalk, kStand, kGesture, kSit, kBend, kFall, kLie, kLeave };
    Kind kind = Kind::kStand;
    double duration_s = 1.0;                  ///< all but kWalk (derived from the path) and kFall
    std::vector<Eigen::Vector2d> waypoints;   ///< kWalk: the path (from the current position)
    std::vector<double> speeds_mps;           ///< kWalk: one per segment, or one for all
    LyingPose lying = LyingPose::kBack;       ///< kFall
};

/// A person's script from a start position and heading.
struct Script {
    Eigen::Vector2d start = Eigen::Vector2d::Zero();
    double heading_rad = 0.0;
    std::vector<Action> actions;
};

/// The state of a scripted person at one instant.
struct PersonState {
    bool present = true;  ///< false while the person has left the scene
    bool fallen = false;  ///< lying on the floor (true from 70 % of the fall on)
    BodyPose pose;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< on the floor
    double heading_rad = 0.0;
    Action::Kind activity = Action::Kind::kStand;
};

constexpr double kFallDurationS = 1.2;

/// A compiled script: action start times and positions, evaluated in O(log n) per query.
class Motion {
public:
    /// Throws percept::Error for an impossible script (negative durations, speeds <= 0, a walk
    /// with no waypoints).
    explicit Motion(Script script);
    PersonState At(double t_s) const;
    double EndTime() const { return end_time_; }
    const Script& script() const { return script_; }

private:
    struct Segment {
        double t0 = 0, t1 = 0;
        Action action;
        Eigen::Vector2d from = Eigen::Vector2d::Zero();
        double heading = 0;
        std::vector<Eigen::Vector2d> path;  // kWalk: from + waypoints
        std::vector<double> cum_time;       // kWalk: time at each path vertex
        LyingPose lying = LyingPose::kBack;  // kFall / kLie
    };
    Script script_;
    std::vector<Segment> segments_;
    double end_time_ = 0;
};

/// The poses the motions are built from (exposed for tests and the renderer's checks).
BodyPose StandingPose(const Eigen::Vector2d& position, double heading);
BodyPose LyingBodyPose(const Eigen::Vector2d& position, double heading, LyingPose kind);

}  // namespace percept::sim
