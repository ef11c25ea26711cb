#pragma once
/// 2D and 3D skeletons on the joint model of JointModel.hpp.

#include "percept/core/JointModel.hpp"
#include "percept/core/Transform.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>

namespace percept {

/// A 2D joint in pixels with the estimator's confidence in [0, 1]. Missing: valid == false.
struct Joint2D {
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
    float score = 0.0f;
    bool valid = false;
};

/// One person's 2D pose in one image.
struct Skeleton2D {
    std::array<Joint2D, kNumJoints> joints{};
    float score = 0.0f;  ///< pose-level confidence
    std::int64_t id = -1;  ///< a per-camera id when the estimator gives one (oracle), else -1

    Joint2D& operator[](Joint j) { return joints[Index(j)]; }
    const Joint2D& operator[](Joint j) const { return joints[Index(j)]; }
    int CountValid() const;
    /// Sets the chest from the shoulders (midpoint, the lower score); invalid without both.
    void DeriveChest();
    /// Marks invalid every valid joint whose pixel is not finite; returns how many.
    int DropNonFiniteJoints();
};

/// A 3D joint (metres) with a 3x3 position covariance (m²) and a confidence in [0, 1].
struct Joint3D {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
    float confidence = 0.0f;
    bool valid = false;
};

/// One person's 3D pose, in a camera's frame or in the world frame.
struct Skeleton3D {
    std::array<Joint3D, kNumJoints> joints{};
    float score = 0.0f;
    std::int64_t id = -1;

    Joint3D& operator[](Joint j) { return joints[Index(j)]; }
    const Joint3D& operator[](Joint j) const { return joints[Index(j)]; }
    int CountValid() const;
    /// Sets the chest from the shoulders: midpoint, covariance (Σl + Σr) / 4, lower confidence;
    /// invalid without both shoulders.
    void DeriveChest();
    /// The skeleton with every joint mapped by T (positions, and covariances rotated: R Σ Rᵀ).
    Skeleton3D Transformed(const Isometry3d& T) const;
    /// Marks invalid every valid joint whose position (with `covariance_too`, or covariance) is
    /// not finite; returns how many.
    int DropNonFiniteJoints(bool covariance_too);
    /// The mean position of the valid, finite joints among `among` (every joint when empty);
    /// nullopt when there is none.
    std::optional<Eigen::Vector3d> MeanPosition(std::initializer_list<Joint> among = {}) const;
};

}  // namespace percept
