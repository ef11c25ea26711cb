#include "percept/track/MotionModel.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>

namespace percept::track {

template <int D>
typename PositionVelocityStateT<D>::Covariance PositionVelocityStateT<D>::Transition(double dt) {
    Covariance F = Covariance::Identity();
    F.template topRightCorner<D, D>() = dt * Matrix::Identity();
    return F;
}

template <int D>
typename PositionVelocityStateT<D>::Covariance PositionVelocityStateT<D>::ProcessNoise(double dt, double q) {
    Covariance Q = Covariance::Zero();
    const Matrix I = Matrix::Identity();
    Q.template topLeftCorner<D, D>() = q * std::pow(dt, 4) / 4 * I;
    Q.template topRightCorner<D, D>() = q * std::pow(dt, 3) / 2 * I;
    Q.template bottomLeftCorner<D, D>() = q * std::pow(dt, 3) / 2 * I;
    Q.template bottomRightCorner<D, D>() = q * dt * dt * I;
    return Q;
}

template <int D>
PositionVelocityStateT<D>::PositionVelocityStateT(const Vector& p, const Matrix& cov, const MotionModelConfig& c)
    : motion_(c) {
    PERCEPT_ENSURE(p.allFinite() && cov.allFinite(), "a track must start from a finite position");
    PERCEPT_ENSURE(std::isfinite(c.initial_velocity_sigma) && c.initial_velocity_sigma > 0,
                   "initial_velocity_sigma must be a positive number of m/s, not {}", c.initial_velocity_sigma);
    PERCEPT_ENSURE(std::isfinite(c.accel_variance) && c.accel_variance >= 0,
                   "accel_variance must be a non-negative number of m²/s⁴, not {}", c.accel_variance);
    x_.template head<D>() = p;
    x_.template tail<D>().setZero();
    P_.setZero();
    P_.template topLeftCorner<D, D>() = cov;
    P_.template bottomRightCorner<D, D>() = c.initial_velocity_sigma * c.initial_velocity_sigma * Matrix::Identity();
}

template <int D>
double PositionVelocityStateT<D>::Mahalanobis2(const Vector& z, const Matrix& R) const {
    const Vector r = z - x_.template head<D>();
    return r.dot((P_.template topLeftCorner<D, D>() + R).ldlt().solve(r));
}

template class PositionVelocityStateT<2>;
template class PositionVelocityStateT<3>;

}  // namespace percept::track
