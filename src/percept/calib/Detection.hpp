#pragma once
/// Finding a board's corners in one image, with sub-pixel refinement.

#include "percept/calib/Board.hpp"
#include "percept/core/Image.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace percept::calib {

/// The corners found in one image: ids (BoardSpec::Corner) and pixels, in id order.
struct BoardDetection {
    std::vector<int> ids;
    std::vector<Eigen::Vector2d> pixels;
    /// Why nothing was found, for messages (empty when corners were found).
    std::string reason;

    bool empty() const { return ids.empty(); }
    std::size_t size() const { return ids.size(); }
};

struct DetectorOptions {
    /// Chessboards: the board is searched in a copy at most this wide (the corners are then
    /// refined at full resolution); 0: search at full resolution.
    int search_width = 640;
    /// Chessboards: OpenCV's quick rejection of images without a board (CALIB_CB_FAST_CHECK).
    bool fast_check = true;
    /// Chessboards: when that search fails, search again with OpenCV's sector-based detector
    /// (findChessboardCornersSB: squares of about 10 px, steep tilts; 30-50 ms at 640x480).
    bool sector_retry = true;
    /// ChArUco: the fewest interpolated corners a detection may have.
    int min_charuco_corners = 6;
};

/// Finds one board in 8-bit grey images. Chessboards: OpenCV's findChessboardCorners, then
/// cornerSubPix with a window from the corner spacing; the order is fixed so that ids mean the
/// same physical corner in every view (handedness from the image, the 180-degree turn from
/// the colour of the squares when BoardSpec::OrientationUnique). ChArUco: ArUco markers, then
/// the corners between them (interpolateCornersCharuco); partial views are allowed. A ChArUco
/// board printed mirrored is recognised and reported as such. Thread-safe (const).
class BoardDetector {
public:
    explicit BoardDetector(BoardSpec board, DetectorOptions options = {});
    ~BoardDetector();
    BoardDetector(BoardDetector&&) noexcept;
    BoardDetector& operator=(BoardDetector&&) noexcept;

    const BoardSpec& board() const { return board_; }
    /// The corners in `gray` (one channel); empty with a reason when the board is not there.
    BoardDetection Detect(ImageView<const std::uint8_t> gray) const;

private:
    struct Impl;
    BoardSpec board_;
    DetectorOptions options_;
    std::unique_ptr<Impl> impl_;
};

/// Grey levels of an RGB image (ITU-R BT.601 weights).
Image<std::uint8_t> ToGray(const ColorImage& rgb);
/// An IR image stretched to 8 bits between its 1st and 99th percentiles.
Image<std::uint8_t> IrToGray(const IrImage& ir);

}  // namespace percept::calib
