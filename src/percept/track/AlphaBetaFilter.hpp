#pragma once
/// The alpha-beta filter (seed thesis Algorithm 2): a joint output option and a baseline.

#include <Eigen/Core>

namespace percept::track {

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

}  // namespace percept::track
