#pragma once
// Conversions between percept's types and OpenCV's for calibration (internal: includes OpenCV).

#include "percept/calib/Board.hpp"
#include "percept/calib/Detection.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Transform.hpp"

#include <opencv2/core.hpp>

#include <vector>

namespace percept::calib::internal {

std::vector<cv::Point3f> ObjectPoints(const BoardSpec& board, const BoardDetection& detection);
std::vector<cv::Point2f> ImagePoints(const BoardDetection& detection);
cv::Mat CameraMatrix(const Intrinsics& k);
/// The 8 coefficients (k1, k2, p1, p2, k3, k4, k5, k6).
cv::Mat DistortionVector(const Intrinsics& k);
Intrinsics FromOpenCv(int width, int height, const cv::Mat& K, const cv::Mat& dist);
Isometry3d ToIsometry(const cv::Mat& rvec, const cv::Mat& tvec);

}  // namespace percept::calib::internal
