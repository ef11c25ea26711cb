#pragma once
/// Simulated board views for testing calibration against known poses: a board held at many
/// placements in view of pairs of a network's cameras (and one laid on the floor), rendered into
/// each camera's grey image by ray casting with supersampling, lens distortion and noise.

#include "percept/calib/Board.hpp"
#include "percept/core/Camera.hpp"
#include "percept/core/Image.hpp"
#include "percept/core/Random.hpp"

#include <cstdint>
#include <vector>

namespace percept::calib {

struct BoardRenderOptions {
    int supersample = 3;        ///< samples per pixel side (anti-aliasing)
    double noise_sigma = 2.0;   ///< grey levels
    int black = 35, white = 215;  ///< the printed black and white as seen
};

/// The board at T_cam_board (board frame in the camera's optical frame) seen by a camera
/// with intrinsics `k`, over a smooth textured background.
Image<std::uint8_t> RenderBoardView(const BoardSpec& board, const Intrinsics& k,
                                    const Isometry3d& T_cam_board, Rng& rng,
                                    const BoardRenderOptions& options = {});

/// The board's depth (millimetres along the optical axis, at pixel centres; 0 off the board)
/// for a camera of intrinsics `k` that sees it at T_cam_board.
DepthImage RenderBoardDepth(const BoardSpec& board, const Intrinsics& k, const Isometry3d& T_cam_board);

/// Fills the pixels of `depth` that hold nothing (0) with the floor (world z = 0) out to 8 m,
/// for a depth camera at T_world_cam with intrinsics `k`.
void AddFloorDepth(const Intrinsics& k, const Isometry3d& T_world_cam, DepthImage& depth);

/// True when every corner of the board projects inside the image with a margin, the board
/// faces the camera (its normal within `max_angle_deg` of the line of sight) and its squares are
/// at least `min_square_px` pixels.
bool BoardVisible(const BoardSpec& board, const Intrinsics& k, const Isometry3d& T_cam_board,
                  double max_angle_deg = 60.0, double min_square_px = 6.0);

struct BoardPlacement {
    Isometry3d T_world_board = Isometry3d::Identity();
    bool on_floor = false;  ///< lying face up on the floor (sets the world frame)
};

/// `count` random placements, each in full view of at least two cameras of `network` (fixed
/// cameras; the imager used is the colour one when the camera has colour, else the IR one),
/// 0.7..1.9 m above the floor, going round the pairs of cameras (a pair that cannot share a
/// view is left out), the board facing the pair with up to 25 degrees of extra
/// tilt; the first is a board lying on the floor in view of as many cameras as possible.
/// Throws percept::Error when the cameras share too little view to place that many.
std::vector<BoardPlacement> PlaceBoards(const NetworkInfo& network, const BoardSpec& board, int count,
                                        std::uint64_t seed);

/// `count` board poses in one camera's frame (T_cam_board) for its intrinsics: the board
/// filling 25-60 % of the image width, its centre spread over the image, tilted up to 45
/// degrees in any direction and rolled up to 30; each fully in view.
std::vector<Isometry3d> SweepBoard(const Intrinsics& k, const BoardSpec& board, int count, std::uint64_t seed);

/// The camera's imager that sees the board (colour if it has one, else IR) and its pose in
/// the world.
const Intrinsics& BoardImager(const CameraInfo& camera);
Isometry3d BoardImagerPose(const CameraInfo& camera);

}  // namespace percept::calib
