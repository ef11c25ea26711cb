#pragma once
/// Rigid transforms. Names follow T_to_from: p_world = T_world_cam * p_cam.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace percept {

using Isometry3d = Eigen::Isometry3d;

/// A rigid transform from a translation and a rotation (normalized here).
Isometry3d MakeTransform(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation);

/// A rigid transform from a 4x4 matrix; throws percept::Error unless the rotation block is
/// orthonormal with determinant +1 (within `tolerance`) and the last row is (0, 0, 0, 1).
Isometry3d TransformFromMatrix(const Eigen::Matrix4d& m, double tolerance = 1e-6);

/// True when `rotation` is orthonormal with determinant +1 within `tolerance`.
bool IsRotation(const Eigen::Matrix3d& rotation, double tolerance = 1e-6);

/// Interpolates between two poses: linear in translation, slerp in rotation; s in [0, 1].
Isometry3d Interpolate(const Isometry3d& a, const Isometry3d& b, double s);

/// Rotation angle (radians) and translation distance (metres) between two poses.
double RotationDistance(const Isometry3d& a, const Isometry3d& b);
double TranslationDistance(const Isometry3d& a, const Isometry3d& b);

/// A pose on the floor plane: x, y (metres) and yaw (radians) about world z.
Isometry3d PlanarPose(double x, double y, double yaw);

}  // namespace percept
