#pragma once
/// One camera's intrinsics from views of a board: view selection, OpenCV's calibrateCamera,
/// outlier views, per-view errors and the uncertainty of each parameter.

#include "percept/calib/Board.hpp"
#include "percept/calib/Detection.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Transform.hpp"

#include <string>
#include <vector>

namespace percept::calib {

/// The lens distortion to estimate: none; "plumb_bob" (k1, k2, p1, p2, k3); "rational"
/// (plumb bob and k4, k5, k6).
enum class DistortionModel { kNone, kPlumbBob, kRational };
DistortionModel ParseDistortionModel(const std::string& name);  ///< "none", "plumb_bob", "rational"
const char* ToString(DistortionModel model);

struct IntrinsicsOptions {
    DistortionModel model = DistortionModel::kPlumbBob;
    /// At most this many views enter the solve, chosen for coverage of the image and variety
    /// of tilt (near-duplicates of a chosen view are skipped).
    int max_views = 40;
    /// After the first solve, views whose RMS error exceeds this many times the median (and
    /// 1 px) are dropped and the solve repeated.
    double outlier_factor = 3.0;
    /// The fewest views the solve accepts.
    int min_views = 4;
    /// Views of fewer corners are not used (partial ChArUco views).
    int min_corners = 8;
};

struct ViewReport {
    std::size_t index = 0;   ///< into the detections given
    bool used = false;       ///< in the final solve
    std::string why_not;     ///< "duplicate", "not selected", "outlier (2.9 px)", ...
    double rms_px = 0;       ///< reprojection RMS in the final model (also for unused views)
    double tilt_deg = 0;     ///< angle between the board's normal and the optical axis
};

struct IntrinsicsResult {
    Intrinsics intrinsics;
    double rms_px = 0;          ///< over every corner of the used views
    std::vector<ViewReport> views;
    int used_views = 0;
    /// Standard deviations from the solve: fx, fy, cx, cy, then the distortion coefficients.
    std::vector<double> sigmas;
    /// Share of the image's 8x6 cells that hold at least one corner of a used view.
    double coverage = 0;
    double max_tilt_deg = 0;    ///< over the used views
};

/// Calibrates a camera of `width` x `height` from the board detections of its views. Throws
/// percept::Error with the reason and what to do when too few views hold the board, when every
/// view is nearly fronto-parallel (the focal length is then not observable), or when the
/// solve fails.
IntrinsicsResult CalibrateIntrinsics(const BoardSpec& board, int width, int height,
                                     const std::vector<BoardDetection>& detections,
                                     const IntrinsicsOptions& options = {});

/// The board's pose in the camera (T_cam_board) from one detection, by PnP on the planar
/// corners (IPPE, then Levenberg-Marquardt). Throws percept::Error when fewer than 4 corners,
/// when they are collinear, or when the board faces away from the camera (mirrored corners).
Isometry3d EstimateBoardPose(const BoardSpec& board, const Intrinsics& intrinsics,
                             const BoardDetection& detection);
/// The RMS distance between the detected corners and the board's corners projected at
/// T_cam_board.
double ReprojectionRms(const BoardSpec& board, const Intrinsics& intrinsics,
                       const BoardDetection& detection, const Isometry3d& T_cam_board);

}  // namespace percept::calib
