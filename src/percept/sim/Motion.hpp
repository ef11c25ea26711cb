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
    /// Extends the motion by one action (as if the script had it last); throws as the
    /// constructor. PopBack() takes the last one back: together they let a planner try actions
    /// without rebuilding the motion (a 10 h random walk was quadratic).
    void Append(const Action& action);
    void PopBack();
    PersonState At(double t_s) const;
    /// At(t_s).position and .present without the body pose (cheap; the planners' clearance).
    bool PositionAt(double t_s, Eigen::Vector2d& position) const;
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
        LyingPose lying_before = LyingPose::kBack;  // the builder's state before this segment
        bool down_before = false;
    };
    Script script_;
    std::vector<Segment> segments_;
    /// The segment active at t (after the end: the last one, held). Precondition: segments.
    const Segment& SegmentAt(double t) const;
    double end_time_ = 0;
    // Where the next appended action starts.
    double t_ = 0;
    Eigen::Vector2d pos_ = Eigen::Vector2d::Zero();
    double heading_ = 0;
    LyingPose lying_ = LyingPose::kBack;
    bool down_ = false;
};

/// The poses the motions are built from (exposed for tests and the renderer's checks).
BodyPose StandingPose(const Eigen::Vector2d& position, double heading);
BodyPose LyingBodyPose(const Eigen::Vector2d& position, double heading, LyingPose kind);

}  // namespace percept::sim
