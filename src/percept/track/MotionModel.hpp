#pragma once
/// The state both position-velocity filters share (KalmanFilter, UnscentedKalmanFilter).
///
/// State: position and velocity (6-D), metres and m/s. Motion model: constant velocity with
/// white-noise acceleration of variance `accel_variance` (m²/s⁴): over dt the process noise is
/// q [dt⁴/4 I, dt³/2 I; dt³/2 I, dt² I]. Measurements are positions with covariance R.

#include <Eigen/Core>

namespace percept::track {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct MotionModelConfig {
    double accel_variance = 4.0;       ///< m²/s⁴: a person's limbs accelerate by a few m/s²
    double initial_velocity_sigma = 1.0;  ///< m/s, for a new track
};

/// The position-velocity state both Kalman filters share: a new track starts at a position
/// with zero velocity of spread `initial_velocity_sigma`.
class PositionVelocityState {
public:
    /// Squared Mahalanobis distance of a measurement from the current position
    /// (innovation covariance H P Hᵀ + R).
    double Mahalanobis2(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) const;

    const Vector6d& state() const { return x_; }
    const Matrix6d& covariance() const { return P_; }
    Eigen::Vector3d position() const { return x_.head<3>(); }
    Eigen::Vector3d velocity() const { return x_.tail<3>(); }

protected:
    /// The constant-velocity transition over dt and its white-noise-acceleration process noise.
    static Matrix6d Transition(double dt);
    static Matrix6d ProcessNoise(double dt, double accel_variance);
    static void Symmetrize(Matrix6d& P) { P = 0.5 * (P + P.transpose()).eval(); }
    /// Throws percept::Error unless the position and its covariance are finite.
    PositionVelocityState(const Eigen::Vector3d& position, const Eigen::Matrix3d& position_cov,
                          const MotionModelConfig& config);
    Vector6d x_;
    Matrix6d P_;
    MotionModelConfig motion_;
};

}  // namespace percept::track
