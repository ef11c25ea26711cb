#include "percept/track/AlphaBetaFilter.hpp"

#include "percept/core/Error.hpp"

namespace percept::track {

AlphaBetaFilter::AlphaBetaFilter(const Eigen::Vector3d& p, double alpha, double beta)
    : x_(p), alpha_(alpha), beta_(beta) {
    PERCEPT_ENSURE(alpha > 0 && alpha <= 1 && beta >= 0 && beta < 2, "need 0 < alpha <= 1 and 0 <= beta < 2");
}

void AlphaBetaFilter::Update(const Eigen::Vector3d& z, double dt) {
    if (dt <= 0) return;
    const Eigen::Vector3d predicted = x_ + v_ * dt;  // Algorithm 2, line 2
    const Eigen::Vector3d r = z - predicted;         // line 3
    x_ = predicted + alpha_ * r;                     // line 4
    v_ += beta_ * r / dt;                            // line 5
}

}  // namespace percept::track
