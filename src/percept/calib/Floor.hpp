#pragma once
/// The floor in calibration: the world frame from the floors that the cameras' depth sees
/// (RANSAC planes, one per camera, made consistent), and how far a camera's own floor lies
/// from the calibrated z = 0.

#include "percept/core/Transform.hpp"
#include "percept/detect/GroundPlane.hpp"

#include <optional>
#include <string>
#include <vector>

namespace percept::calib {

/// One camera's pose in the solve's reference frame and the floor its depth sees (camera frame,
/// normal up).
struct CameraFloor {
    std::string id;
    Isometry3d T_ref_cam = Isometry3d::Identity();
    detect::Plane floor_cam;
};

/// The world frame (T_world_ref) from the cameras' floors: z along their mean normal, z = 0 on
/// their mean plane, the origin below the reference camera (at `T_ref_reference` in the solve's
/// frame), x along its optical axis projected on the floor. Throws percept::Error without
/// floors, or when the reference camera looks straight down (no heading).
Isometry3d WorldFromFloors(const std::vector<CameraFloor>& floors, const Isometry3d& T_ref_reference);

/// How far a camera's own floor is from the world's z = 0 for a camera at T_world_cam.
struct FloorResidual {
    double tilt_deg = 0;   ///< between the calibrated and the measured floor normal
    double height_mm = 0;  ///< the camera's height: measured minus calibrated
};
FloorResidual FloorResidualOf(const Isometry3d& T_world_cam, const detect::Plane& floor_cam);

/// The pose that puts the camera's measured floor at z = 0 of the world, keeping the camera's
/// horizontal position and its heading (the smallest rotation of its up axis).
Isometry3d LevelOnFloor(const Isometry3d& T_world_cam, const detect::Plane& floor_cam);

/// The median plane of a camera's per-frame floors (each normal component and the height the
/// median over the frames); nullopt with fewer than `min_frames`.
std::optional<detect::Plane> MedianPlane(const std::vector<detect::Plane>& planes, std::size_t min_frames = 5);

}  // namespace percept::calib
