#pragma once
/// The constant-velocity Kalman filter (MotionModel.hpp): 3-D for the skeleton tracker's
/// centroids, 2-D for the people tracker's floor positions.

#include "percept/track/MotionModel.hpp"

namespace percept::track {

/// The linear Kalman filter of D-dimensional positions.
template <int D>
class KalmanFilterT : public PositionVelocityStateT<D> {
public:
    using Base = PositionVelocityStateT<D>;
    using typename Base::Matrix;
    using typename Base::Vector;
    KalmanFilterT(const Vector& position, const Matrix& position_cov, const MotionModelConfig& config = {});
    /// Moves the state dt seconds ahead (dt >= 0; dt = 0 does nothing).
    void Predict(double dt);
    /// Updates with a position measurement of covariance R (Joseph form).
    void Update(const Vector& z, const Matrix& R);
};

extern template class KalmanFilterT<2>;
extern template class KalmanFilterT<3>;
using KalmanFilter = KalmanFilterT<3>;

}  // namespace percept::track
