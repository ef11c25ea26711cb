#pragma once
/// Fine registration of one camera's person points to another's (seed thesis Sec. 3.3.2,
/// Eq. 3.3): iterative closest point on voxel-downsampled clouds, at most 30 iterations,
/// point-to-plane (Chen & Medioni 1992; linearized least squares, Low 2004) or point-to-point
/// (Besl & McKay 1992, closed form by SVD, Arun et al. 1987).
///
/// The clouds are already in the world frame through the calibration, so ICP may only correct
/// what the calibration and the depth error could have left: a result that moves the source by
/// more than max_translation_m or max_rotation_deg is refused (the identity is used, and the
/// result says why). The hot path never throws.

#include "percept/core/Transform.hpp"

#include <Eigen/Core>

#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace percept::fusion {

struct IcpConfig {
    double voxel_m = 0.03;              ///< downsampling of both clouds
    int max_iterations = 30;            ///< seed: 30
    double max_correspondence_m = 0.05;  ///< farther nearest neighbours are not pairs
    bool point_to_plane = true;
    int normal_neighbours = 10;         ///< for the target's normals (point-to-plane)
    double converged_m = 5e-4;          ///< stop when an update moves less than this
    int min_correspondences = 30;       ///< fewer pairs: refused (too little overlap)
    double max_translation_m = 0.10;    ///< guard: the calibration error could not be more
    double max_rotation_deg = 5.0;
    /// The result must lower the pairs' RMS distance by this fraction (else the identity is
    /// kept: clouds of two sides of a person barely overlap, and ICP then slides).
    double min_improvement = 0.05;
};

enum class IcpStatus : std::uint8_t { kAccepted, kTooFewPoints, kTooLittleOverlap, kMovedTooFar, kDiverged, kNoImprovement };
std::string_view ToString(IcpStatus status);

struct IcpResult {
    Isometry3d T_target_source = Isometry3d::Identity();  ///< identity unless accepted
    IcpStatus status = IcpStatus::kTooFewPoints;
    int iterations = 0, correspondences = 0;
    double rmse_m = 0;          ///< of the final pairs
    double initial_rmse_m = 0;  ///< of the first iteration's pairs
    bool accepted() const { return status == IcpStatus::kAccepted; }
};

/// Voxel-grid downsampling: the centroid of the finite points of each occupied voxel.
std::vector<Eigen::Vector3f> VoxelDownsample(std::span<const Eigen::Vector3f> points, double voxel_m);

/// A registration target prepared once (downsampled, a neighbour grid, normals), for several
/// sources registered onto it. Built with the config the registrations use.
class IcpTarget {
public:
    IcpTarget(std::span<const Eigen::Vector3f> points, const IcpConfig& config);
    ~IcpTarget();
    IcpTarget(IcpTarget&&) noexcept;
    std::size_t size() const;  ///< points after downsampling

private:
    friend IcpResult AlignIcp(std::span<const Eigen::Vector3f>, const IcpTarget&, const IcpConfig&);
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Registers `source` onto `target` (same frame). See the file comment.
IcpResult AlignIcp(std::span<const Eigen::Vector3f> source, const IcpTarget& target, const IcpConfig& config = {});
/// The same, preparing the target for this one registration.
IcpResult AlignIcp(std::span<const Eigen::Vector3f> source, std::span<const Eigen::Vector3f> target, const IcpConfig& config = {});

}  // namespace percept::fusion
