#pragma once
/// The state the position-velocity filters share (KalmanFilterT, UnscentedKalmanFilter), in
/// D dimensions: 3 for skeleton joints and centroids, 2 for people on the floor.
///
/// State: position and velocity (2D values), metres and m/s. Motion model: constant velocity
/// with white-noise acceleration of variance `accel_variance` (m²/s⁴): over dt the process noise
/// is q [dt⁴/4 I, dt³/2 I; dt³/2 I, dt² I]. Measurements are positions with covariance R.

#include <Eigen/Core>

namespace percept::track {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct MotionModelConfig {
    double accel_variance = 4.0;       ///< m²/s⁴: a person's limbs accelerate by a few m/s²
    double initial_velocity_sigma = 1.0;  ///< m/s, for a new track
};

/// The position-velocity state of D-dimensional positions: a new track starts at a position
/// with zero velocity of spread `initial_velocity_sigma`.
template <int D>
class PositionVelocityStateT {
public:
    using Vector = Eigen::Matrix<double, D, 1>;
    using Matrix = Eigen::Matrix<double, D, D>;
    using State = Eigen::Matrix<double, 2 * D, 1>;
    using Covariance = Eigen::Matrix<double, 2 * D, 2 * D>;

    /// Squared Mahalanobis distance of a measurement from the current position
    /// (innovation covariance H P Hᵀ + R).
    double Mahalanobis2(const Vector& z, const Matrix& R) const;

    const State& state() const { return x_; }
    const Covariance& covariance() const { return P_; }
    Vector position() const { return x_.template head<D>(); }
    Vector velocity() const { return x_.template tail<D>(); }

protected:
    /// The constant-velocity transition over dt and its white-noise-acceleration process noise.
    static Covariance Transition(double dt);
    static Covariance ProcessNoise(double dt, double accel_variance);
    static void Symmetrize(Covariance& P) { P = 0.5 * (P + P.transpose()).eval(); }
    /// Throws percept::Error unless the position and its covariance are finite and the motion
    /// model's values are valid.
    PositionVelocityStateT(const Vector& position, const Matrix& position_cov, const MotionModelConfig& config);
    State x_;
    Covariance P_;
    MotionModelConfig motion_;
};

extern template class PositionVelocityStateT<2>;
extern template class PositionVelocityStateT<3>;
using PositionVelocityState = PositionVelocityStateT<3>;

}  // namespace percept::track
