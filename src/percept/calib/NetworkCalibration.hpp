#pragma once
/// The poses of a network's cameras from board placements seen by several of them: PnP per
/// view, a spanning start over the camera-placement graph, then one joint non-linear least
/// squares over every camera pose and board placement (Ceres, robust loss), outlier views
/// dropped and the solve repeated, and the uncertainty of each camera pose.

#include "percept/calib/Board.hpp"
#include "percept/calib/Detection.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Transform.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace percept::calib {

/// One camera's view of one board placement (the board held still: the same pose for every
/// camera that sees it).
struct BoardView {
    std::string camera_id;
    std::int64_t placement = 0;
    BoardDetection detection;
};

struct CameraToCalibrate {
    std::string id;
    Intrinsics intrinsics;  ///< of the image the board was detected in
};

struct NetworkOptions {
    std::string reference;   ///< the camera at the origin of the solve; empty: the first camera
    double huber_px = 1.0;   ///< robust loss: quadratic below, linear above
    /// After a solve, views whose RMS exceeds max(this, 4 x the median view RMS) are dropped
    /// and the solve repeated (a wrong detection, a board that moved between cameras).
    double max_view_rms_px = 2.0;
    int min_corners = 6;     ///< views of fewer corners are not used
    int max_iterations = 100;
    bool covariance = true;  ///< estimate each camera pose's uncertainty
    /// Ceres's sparse Schur complement (the default); false: the dense one (the benchmark's
    /// baseline, slower from a few hundred placements on).
    bool sparse = true;
};

struct CameraPoseReport {
    std::string id;
    bool connected = false;         ///< shares board placements with the reference, directly or not
    Isometry3d T_ref_cam = Isometry3d::Identity();  ///< the camera in the reference camera's frame
    int views = 0;                  ///< views used
    int dropped = 0;                ///< views dropped as outliers
    double rms_px = 0;              ///< over the used views' corners
    double sigma_position_mm = 0;   ///< 1-sigma, from the solve's covariance (0: not computed)
    double sigma_rotation_deg = 0;
};

struct DroppedView {
    std::string camera_id;
    std::int64_t placement = 0;
    double rms_px = 0;
    std::string reason;
};

struct NetworkResult {
    std::vector<CameraPoseReport> cameras;  ///< in the order given
    std::vector<std::int64_t> placements;   ///< used placements
    std::vector<Isometry3d> T_ref_board;    ///< their poses, same order
    std::vector<DroppedView> dropped;
    double rms_px = 0;                      ///< over all used corners
    int iterations = 0;
    double solve_seconds = 0;
    /// The cameras that share no placement with the reference's component (not posed).
    std::vector<std::string> unconnected() const;
};

/// Solves the camera poses. Throws percept::Error when the reference camera is unknown or sees
/// no placement shared with another camera, or when no placement is seen by two cameras.
/// Cameras that cannot be connected are reported (connected == false), never guessed.
NetworkResult CalibrateNetwork(const BoardSpec& board, const std::vector<CameraToCalibrate>& cameras,
                               const std::vector<BoardView>& views, const NetworkOptions& options = {});

/// The world frame of a board laid face up on the floor: origin at the board's origin, x along
/// the board's x, z up (T_board_world, a half turn about the board's x axis).
Isometry3d FloorBoardToWorld();

}  // namespace percept::calib
