#pragma once
/// The moving average of the last k measurements (the MAF_k baseline).

#include <Eigen/Core>

#include <cstddef>
#include <deque>

namespace percept::track {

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
