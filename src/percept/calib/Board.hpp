#pragma once
/// Calibration targets: chessboards and ChArUco boards, their corner geometry, and printing.
///
/// Board frame (OpenCV's): origin at the outer top-left corner of the printed squares, x along
/// the columns, y down the rows, z into the board (away from a viewer who reads it). Corner ids
/// run row by row over the inner corners: id = row * InnerCornersX() + column, at
/// ((column + 1) * square, (row + 1) * square, 0).

#include "percept/core/Image.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <string>

namespace percept::calib {

enum class BoardType { kChessboard, kCharuco };

struct BoardSpec {
    BoardType type = BoardType::kChessboard;
    int squares_x = 10;       ///< squares along x (columns)
    int squares_y = 7;        ///< squares along y (rows)
    double square_m = 0.025;  ///< side of one square
    double marker_m = 0.0;    ///< ChArUco: side of a marker inside a white square
    std::string dictionary = "DICT_5X5_100";  ///< ChArUco: OpenCV's predefined dictionary name

    int InnerCornersX() const { return squares_x - 1; }
    int InnerCornersY() const { return squares_y - 1; }
    int CornerCount() const { return InnerCornersX() * InnerCornersY(); }
    double WidthM() const { return squares_x * square_m; }
    double HeightM() const { return squares_y * square_m; }
    /// The corner's position in the board frame. Precondition: 0 <= id < CornerCount().
    Eigen::Vector3d Corner(int id) const;
    /// True when a chessboard's 180-degree turn can be told from the colours of its squares
    /// (an even and an odd number of squares), so that two cameras agree on corner ids.
    bool OrientationUnique() const;

    /// Throws percept::Error for sizes outside 3..64 squares, a square outside 1 mm..2 m, a
    /// marker not smaller than its square, an unknown dictionary, or too few markers in it.
    void Validate() const;
    /// The text form ParseBoardSpec reads back.
    std::string ToString() const;
};

/// Reads "chessboard:COLSxROWS:SQUARE_M" (inner corners, as OpenCV counts a chessboard, e.g.
/// "chessboard:9x6:0.025") or "charuco:COLSxROWS:SQUARE_M:MARKER_M[:DICT]" (squares, as
/// OpenCV's CharucoBoard counts them, e.g. "charuco:5x7:0.04:0.03:DICT_5X5_100"). Throws
/// percept::Error with the expected form on anything else.
BoardSpec ParseBoardSpec(const std::string& text);

/// The board drawn in grey levels at `px_per_square` pixels per square, with a white margin of
/// one square on every side (detectors need the quiet zone). Pixel (0, 0) is the margin's
/// top-left corner; the board's origin is at (px_per_square, px_per_square) minus half a pixel.
Image<std::uint8_t> DrawBoard(const BoardSpec& board, int px_per_square);

/// Writes the board for printing: ".pdf" (one page of exactly the board's size plus the margin,
/// the board as a lossless image scaled to its metric size: print at 100%, no "fit to page")
/// or ".png" (300 dpi). Throws percept::Error for another extension or an I/O failure.
void WriteBoard(const std::filesystem::path& file, const BoardSpec& board);

}  // namespace percept::calib
