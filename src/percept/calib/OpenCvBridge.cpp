#include "percept/calib/internal/OpenCvBridge.hpp"

#include <opencv2/calib3d.hpp>

namespace percept::calib::internal {

std::vector<cv::Point3f> ObjectPoints(const BoardSpec& board, const BoardDetection& detection) {
    std::vector<cv::Point3f> out;
    out.reserve(detection.size());
    for (int id : detection.ids) {
        const Eigen::Vector3d p = board.Corner(id);
        out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
    }
    return out;
}

std::vector<cv::Point2f> ImagePoints(const BoardDetection& detection) {
    std::vector<cv::Point2f> out;
    out.reserve(detection.size());
    for (const auto& p : detection.pixels) out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    return out;
}

cv::Mat CameraMatrix(const Intrinsics& k) {
    return (cv::Mat_<double>(3, 3) << k.fx(), 0, k.cx(), 0, k.fy(), k.cy(), 0, 0, 1);
}

cv::Mat DistortionVector(const Intrinsics& k) {
    cv::Mat d(1, 8, CV_64F);
    for (int i = 0; i < 8; ++i) d.at<double>(i) = k.distortion()[static_cast<std::size_t>(i)];
    return d;
}

Intrinsics FromOpenCv(int width, int height, const cv::Mat& K, const cv::Mat& dist) {
    Intrinsics::Distortion d{};
    cv::Mat dd;
    dist.convertTo(dd, CV_64F);
    for (int i = 0; i < std::min<int>(8, static_cast<int>(dd.total())); ++i) d[static_cast<std::size_t>(i)] = dd.at<double>(i);
    return Intrinsics(width, height, K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2), d);
}

Isometry3d ToIsometry(const cv::Mat& rvec, const cv::Mat& tvec) {
    cv::Mat R;
    cv::Rodrigues(rvec, R);
    Isometry3d T = Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at<double>(r, c);
        T.translation()(r) = tvec.at<double>(r);
    }
    return T;
}

}  // namespace percept::calib::internal
