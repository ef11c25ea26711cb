#pragma once
/// Pictures and checks for a calibration's report: where the corners of the used views lie in
/// the image (with their residuals), the network from above with each camera's field of view,
/// and the board's metric size against a depth image.

#include "percept/calib/Board.hpp"
#include "percept/calib/Detection.hpp"
#include "percept/core/Camera.hpp"
#include "percept/core/Image.hpp"

#include <vector>

namespace percept::calib {

/// The image area (`k`'s size) with every corner of the given views as a dot, coloured per
/// view, and its residual (detected minus projected, drawn 20 times longer) as a red line.
/// `T_cam_board[i]` is view i's board pose; empty poses draw the corners only.
ColorImage DrawCoverage(const BoardSpec& board, const Intrinsics& k, const std::vector<BoardDetection>& views,
                        const std::vector<Isometry3d>& T_cam_board);

/// The network from above: the floor grid (1 m), each fixed camera as a dot with its id and its
/// field of view on the floor plane out to `range_m` (at most the cameras' extent).
ColorImage DrawTopView(const NetworkInfo& network, double range_m = 6.0);

/// The median, over the board's corners, of the depth measured at each corner divided by the
/// depth the board pose says (1: the board's printed size is right; 1.25: the squares are 25%
/// larger than given). `T_depth_board` is the board in the depth camera's frame; `depth` is in
/// `unit_m` metres per count. NaN when fewer than 5 corners have depth.
double BoardDepthRatio(const BoardSpec& board, const Intrinsics& depth_k, const Isometry3d& T_depth_board,
                       const DepthImage& depth, double unit_m);

}  // namespace percept::calib
