#pragma once
/// The constant-velocity Kalman filter (the skeleton tracker's centroids; MotionModel.hpp).

#include "percept/track/MotionModel.hpp"

namespace percept::track {

/// The linear Kalman filter.
class KalmanFilter : public PositionVelocityState {
public:
    KalmanFilter(const Eigen::Vector3d& position, const Eigen::Matrix3d& position_cov,
                 const MotionModelConfig& config = {});
    /// Moves the state dt seconds ahead (dt >= 0; dt = 0 does nothing).
    void Predict(double dt);
    /// Updates with a position measurement of covariance R.
    void Update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R);
};

}  // namespace percept::track
