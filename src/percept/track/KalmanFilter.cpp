#include "percept/track/KalmanFilter.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/LU>

namespace percept::track {

template <int D>
KalmanFilterT<D>::KalmanFilterT(const Vector& p, const Matrix& cov, const MotionModelConfig& c) : Base(p, cov, c) {}

template <int D>
void KalmanFilterT<D>::Predict(double dt) {
    if (dt <= 0) return;
    const auto F = Base::Transition(dt);
    this->x_ = F * this->x_;
    this->P_ = F * this->P_ * F.transpose() + Base::ProcessNoise(dt, this->motion_.accel_variance);
    Base::Symmetrize(this->P_);
}

template <int D>
void KalmanFilterT<D>::Update(const Vector& z, const Matrix& R) {
    using Gain = Eigen::Matrix<double, 2 * D, D>;
    const Matrix S = this->P_.template topLeftCorner<D, D>() + R;
    const Gain K = this->P_.template leftCols<D>() * S.inverse();
    this->x_ += K * (z - this->x_.template head<D>());
    // Joseph form: stays symmetric positive definite under rounding.
    Eigen::Matrix<double, D, 2 * D> H = Eigen::Matrix<double, D, 2 * D>::Zero();
    H.template leftCols<D>().setIdentity();
    const typename Base::Covariance IKH = Base::Covariance::Identity() - K * H;
    this->P_ = IKH * this->P_ * IKH.transpose() + K * R * K.transpose();
    Base::Symmetrize(this->P_);
}

template class KalmanFilterT<2>;
template class KalmanFilterT<3>;

}  // namespace percept::track
