#include "percept/track/MotionModel.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>

namespace percept::track {

Matrix6d PositionVelocityState::Transition(double dt) {
    Matrix6d F = Matrix6d::Identity();
    F.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
    return F;
}

Matrix6d PositionVelocityState::ProcessNoise(double dt, double q) {
    Matrix6d Q = Matrix6d::Zero();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    Q.topLeftCorner<3, 3>() = q * std::pow(dt, 4) / 4 * I;
    Q.topRightCorner<3, 3>() = q * std::pow(dt, 3) / 2 * I;
    Q.bottomLeftCorner<3, 3>() = q * std::pow(dt, 3) / 2 * I;
    Q.bottomRightCorner<3, 3>() = q * dt * dt * I;
    return Q;
}

PositionVelocityState::PositionVelocityState(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov,
                                             const MotionModelConfig& c)
    : motion_(c) {
    PERCEPT_ENSURE(p.allFinite() && cov.allFinite(), "a track must start from a finite position");
    PERCEPT_ENSURE(std::isfinite(c.initial_velocity_sigma) && c.initial_velocity_sigma > 0,
                   "initial_velocity_sigma must be a positive number of m/s, not {}", c.initial_velocity_sigma);
    PERCEPT_ENSURE(std::isfinite(c.accel_variance) && c.accel_variance >= 0,
                   "accel_variance must be a non-negative number of m²/s⁴, not {}", c.accel_variance);
    x_.head<3>() = p;
    x_.tail<3>().setZero();
    P_.setZero();
    P_.topLeftCorner<3, 3>() = cov;
    P_.bottomRightCorner<3, 3>() =
        c.initial_velocity_sigma * c.initial_velocity_sigma * Eigen::Matrix3d::Identity();
}

double PositionVelocityState::Mahalanobis2(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) const {
    const Eigen::Vector3d r = z - x_.head<3>();
    return r.dot((P_.topLeftCorner<3, 3>() + R).ldlt().solve(r));
}

}  // namespace percept::track
