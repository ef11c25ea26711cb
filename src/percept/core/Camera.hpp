#pragma once
/// A camera of the network: its streams, intrinsics and extrinsics (a "network.yaml" entry).

#include "percept/core/Intrinsics.hpp"
#include "percept/core/Transform.hpp"

#include <optional>
#include <string>
#include <vector>

namespace percept {

/// Where a camera is mounted: fixed in the world, or on a robot whose pose changes over time.
enum class Mount { kFixed, kRobot };

/// One camera. Its own frame ("cam") is the depth sensor's optical frame when it has depth,
/// else the color sensor's. Invariant (checked by Validate): at least one stream; depth and ir
/// need `depth`; color needs `color`.
struct CameraInfo {
    std::string id;                  ///< unique in the network, [A-Za-z0-9_-]+
    std::string sensor = "generic";  ///< model name: kinect2, kinect1, realsense, sim, ...
    double rate_hz = 30.0;           ///< nominal frame rate
    bool has_depth = true;
    bool has_color = true;
    bool has_ir = false;
    std::optional<Intrinsics> depth;  ///< depth (and IR) imager
    std::optional<Intrinsics> color;  ///< color imager
    /// Pose of the color imager in the camera frame (identity: color registered to depth).
    Isometry3d T_cam_color = Isometry3d::Identity();
    Mount mount = Mount::kFixed;
    /// kFixed: pose of the camera in the world. kRobot: pose of the camera on the robot base
    /// (T_base_cam); the world pose then comes from the robot's trajectory.
    Isometry3d T_world_cam = Isometry3d::Identity();
    double depth_unit_m = 0.001;  ///< metres per depth count (0.001: millimetres)

    /// Throws percept::Error naming the camera and the problem when the invariant fails (also
    /// for a pose translation outside +-kMaxTranslationM).
    void Validate() const;
    static constexpr double kMaxTranslationM = 1e5;
};

/// The cameras of one network or recording.
struct NetworkInfo {
    std::string name;
    std::vector<CameraInfo> cameras;

    /// The camera with this id, or nullptr.
    const CameraInfo* Find(const std::string& id) const;
    /// Validates every camera and that ids are unique.
    void Validate() const;
};

}  // namespace percept
