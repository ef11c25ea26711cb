#pragma once
/// Filters for tracking points in 3D: a constant-velocity Kalman filter, its unscented
/// counterpart (one per joint in the skeleton tracker, seed thesis Sec. 4.2.3), the alpha-beta
/// filter (seed thesis Algorithm 2) and a moving average (the MAF_k baseline).
///
/// State: position and velocity (6-D), metres and m/s. Motion model: constant velocity with
/// white-noise acceleration of variance `accel_variance` (m²/s⁴): over dt the process noise is
/// q [dt⁴/4 I, dt³/2 I; dt³/2 I, dt² I]. Measurements are positions with covariance R.

#include <Eigen/Core>

#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <optional>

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
    /// Throws percept::Error unless the position and its covariance are finite.
    PositionVelocityState(const Eigen::Vector3d& position, const Eigen::Matrix3d& position_cov,
                          const MotionModelConfig& config);
    Vector6d x_;
    Matrix6d P_;
    MotionModelConfig motion_;
};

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

/// Seed thesis Algorithm 2: predict x + v dt, then x += alpha r, v += beta r / dt.
class AlphaBetaFilter {
public:
    /// Defaults: alpha 0.5 and beta = alpha^2 / (2 - alpha), the steady-state optimal pair of
    /// the alpha-beta tracker (the Benedict-Bordner relation, 1962).
    AlphaBetaFilter(const Eigen::Vector3d& position, double alpha = 0.5, double beta = 0.25 / 1.5);
    /// One step with a measurement dt seconds after the previous one (dt > 0).
    void Update(const Eigen::Vector3d& z, double dt);
    const Eigen::Vector3d& position() const { return x_; }
    const Eigen::Vector3d& velocity() const { return v_; }

private:
    Eigen::Vector3d x_, v_ = Eigen::Vector3d::Zero();
    double alpha_, beta_;
};

/// The mean of the last k measurements (MAF_k).
class MovingAverageFilter {
public:
    explicit MovingAverageFilter(std::size_t k);
    void Update(const Eigen::Vector3d& z);
    Eigen::Vector3d position() const;
    std::size_t size() const { return window_.size(); }

private:
    std::size_t k_;
    std::deque<Eigen::Vector3d> window_;
    Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
};

}  // namespace percept::track
