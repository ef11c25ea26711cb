#include "percept/track/KalmanFilter.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/LU>

namespace percept::track {

KalmanFilter::KalmanFilter(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov, const MotionModelConfig& c)
    : PositionVelocityState(p, cov, c) {}

void KalmanFilter::Predict(double dt) {
    if (dt <= 0) return;
    const Matrix6d F = Transition(dt);
    x_ = F * x_;
    P_ = F * P_ * F.transpose() + ProcessNoise(dt, motion_.accel_variance);
    Symmetrize(P_);
}

void KalmanFilter::Update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) {
    const Eigen::Matrix3d S = P_.topLeftCorner<3, 3>() + R;
    const Eigen::Matrix<double, 6, 3> K = P_.leftCols<3>() * S.inverse();
    x_ += K * (z - x_.head<3>());
    // Joseph form: stays symmetric positive definite under rounding.
    Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
    H.leftCols<3>().setIdentity();
    const Matrix6d IKH = Matrix6d::Identity() - K * H;
    P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
    Symmetrize(P_);
}

}  // namespace percept::track
