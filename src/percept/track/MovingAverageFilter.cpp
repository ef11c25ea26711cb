#include "percept/track/MovingAverageFilter.hpp"

#include "percept/core/Error.hpp"

namespace percept::track {

MovingAverageFilter::MovingAverageFilter(std::size_t k) : k_(k) {
    PERCEPT_ENSURE(k >= 1, "the moving average needs a window of at least 1");
}

void MovingAverageFilter::Update(const Eigen::Vector3d& z) {
    window_.push_back(z);
    sum_ += z;
    if (window_.size() > k_) {
        sum_ -= window_.front();
        window_.pop_front();
    }
}

Eigen::Vector3d MovingAverageFilter::position() const {
    return window_.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sum_ / static_cast<double>(window_.size()));
}

}  // namespace percept::track
