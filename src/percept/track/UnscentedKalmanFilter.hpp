#pragma once
/// The unscented Kalman filter with the constant-velocity model: one per joint in the skeleton
/// tracker (seed thesis Sec. 4.2.3), with non-linear (bearing-only) updates.

#include "percept/track/MotionModel.hpp"

#include <functional>
#include <limits>
#include <optional>

namespace percept::track {

struct UkfConfig {
    MotionModelConfig motion;
    double alpha = 1.0, beta = 2.0, kappa = 0.0;  ///< sigma-point spread (Van der Merwe)
};

/// The unscented Kalman filter with the same model (sigma points through the motion and the
/// measurement functions); for this linear model it equals the Kalman filter, which the tests
/// check, and it is the place where non-linear models (bearing-only, angles) plug in.
class UnscentedKalmanFilter : public PositionVelocityState {
public:
    UnscentedKalmanFilter(const Eigen::Vector3d& position, const Eigen::Matrix3d& position_cov,
                          const UkfConfig& config = {});
    /// From a whole state (position, velocity) and its 6x6 covariance. Throws percept::Error
    /// when either is not finite.
    static UnscentedKalmanFilter FromState(const Vector6d& state, const Matrix6d& covariance, const UkfConfig& config);
    /// Moves the state dt seconds ahead (dt <= 0 does nothing). Throws percept::Error when the
    /// covariance is not positive definite even after jitter, or the result is not finite.
    void Predict(double dt);
    /// Updates with a position measurement of covariance R. Throws as Predict.
    void Update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R);
    /// A non-linear measurement z = h(x) + noise of covariance R (e.g. a pixel through a camera
    /// projection: the bearing-only update), through the unscented transform. h returns an
    /// empty vector where it is undefined (behind the camera): then nothing is updated and
    /// nullopt returned. Otherwise returns the squared Mahalanobis distance of the innovation,
    /// and updates only when it is at most `gate`. Throws as Predict.
    std::optional<double> UpdateNonlinear(const std::function<Eigen::VectorXd(const Vector6d&)>& h,
                                          const Eigen::VectorXd& z, const Eigen::MatrixXd& R,
                                          double gate = std::numeric_limits<double>::infinity());
    /// The unscented transform of the current state's distribution through f, with the
    /// filter's own sigma points and weights: the mean and covariance of f(x).
    struct Moments {
        Eigen::VectorXd mean;
        Eigen::MatrixXd covariance;
    };
    Moments Transform(const std::function<Eigen::VectorXd(const Vector6d&)>& f) const;

private:
    /// The 13 sigma points of the current state.
    Eigen::Matrix<double, 6, 13> SigmaPoints() const;

    double lambda_ = 0;
    Eigen::Matrix<double, 13, 1> wm_, wc_;  ///< mean and covariance weights of the sigma points
};

}  // namespace percept::track
