#pragma once
/// A simulation scenario: the scene, the cameras, the people and their scripts, the robot.
/// Scenario files are YAML (docs/simulation.md); LoadScenario reads and checks them.

#include "percept/core/Camera.hpp"
#include "percept/sim/Body.hpp"
#include "percept/sim/Motion.hpp"
#include "percept/sim/Scene.hpp"
#include "percept/sim/Sensor.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace percept::sim {

struct CameraSpec {
    std::string id;
    SensorModel sensor = SensorModel::Kinect2();
    Mount mount = Mount::kFixed;
    /// Fixed: world frame. Robot: the robot base frame (x forward, z up, origin on the floor).
    Eigen::Vector3d position = Eigen::Vector3d(0, 0, 2.5);
    Eigen::Vector3d look_at = Eigen::Vector3d(1, 0, 1);
    double rate_hz = 30;
    double jitter_ms = 1.0;       ///< std dev of the capture time around the nominal period
    double drop_rate = 0.0;       ///< probability that a frame is lost
    double clock_offset_ms = 0.0; ///< the camera clock minus true time
    bool color = true, ir = true;
    int color_width = 0, color_height = 0;  ///< 0: color at the depth resolution
    std::string where;  ///< "file:line" for messages
};

struct PersonSpec {
    std::int64_t id = 0;
    std::string name;
    BodyShape shape;
    Eigen::Vector3f skin, hair, shirt, trousers, shoes;  ///< albedo in [0, 1]
    int face_id = 0;  ///< a stable face texture id (for face re-identification work)
    Script script;
};

struct RobotSpec {
    std::vector<Eigen::Vector2d> patrol;  ///< waypoints, visited in a loop
    double speed_mps = 0.4;
    double turn_rate = 0.8;               ///< rad/s when turning in place at a waypoint
    double drift_per_m = 0.0;             ///< odometry drift of the recorded pose, m per m driven
};

/// The longest scenario: 10 hours (the scripts and the frame schedule grow with it).
inline constexpr double kMaxScenarioDurationS = 36000;

struct Scenario {
    std::string name, description;
    std::uint64_t seed = 1;
    double duration_s = 10;
    double truth_rate_hz = 30;
    bool lights = true;  ///< false: no color stream anywhere (a dark room)
    Scene scene;
    std::vector<CameraSpec> cameras;
    std::vector<PersonSpec> people;
    std::optional<RobotSpec> robot;
};

/// Reads a scenario file. Throws percept::Error naming the file, line and field for malformed
/// YAML, unknown keys, impossible poses (a person inside furniture or outside the room, an
/// unknown lying pose, a height outside 1.2..2.3 m) and cameras outside the room.
Scenario LoadScenario(const std::filesystem::path& file);
Scenario ParseScenario(const std::string& text, const std::string& source);

/// The camera's pose from a position and a point it looks at (x right, y down, z forward).
Isometry3d LookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target);

}  // namespace percept::sim
