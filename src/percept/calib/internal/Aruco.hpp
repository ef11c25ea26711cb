#pragma once
// OpenCV's ArUco objects for a board (internal: includes OpenCV).

#include "percept/calib/Board.hpp"

#include <opencv2/aruco/charuco.hpp>

#include <string>

namespace percept::calib::internal {

/// The number of markers in OpenCV's predefined dictionary `name` (e.g. "DICT_5X5_100");
/// throws percept::Error listing the known names for another.
int DictionarySize(const std::string& name);
cv::Ptr<cv::aruco::Dictionary> MakeDictionary(const std::string& name);
/// OpenCV's CharucoBoard for a ChArUco spec. Precondition: board.type == kCharuco.
cv::Ptr<cv::aruco::CharucoBoard> MakeCharuco(const BoardSpec& board);

}  // namespace percept::calib::internal
