// OpenCV FileStorage calibrations (YAML / XML), one file per camera, into a percept network.
#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"
#include "percept/io/CalibrationFormats.hpp"
#include "percept/io/internal/CalibrationCommon.hpp"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cmath>
#include <set>

namespace percept::io {
namespace {

// The first of `names` present in `fs`, or an empty node.
cv::FileNode FirstOf(const cv::FileStorage& fs, std::initializer_list<const char*> names) {
    for (const char* n : names) {
        cv::FileNode node = fs[n];
        if (!node.empty()) return node;
    }
    return {};
}

// A matrix node (!!opencv-matrix or a plain sequence of numbers) as doubles, row-major.
std::vector<double> Numbers(const cv::FileNode& node, const char* what) {
    std::vector<double> v;
    if (node.isMap()) {
        cv::Mat m;
        node >> m;
        if (m.empty()) PERCEPT_THROW("{} is not a matrix", what);
        m.convertTo(m, CV_64F);
        m = m.reshape(1, 1);
        v.assign(m.ptr<double>(), m.ptr<double>() + m.total());
    } else if (node.isSeq()) {
        for (const auto& e : node) {
            if (!e.isReal() && !e.isInt()) PERCEPT_THROW("{} holds a value that is not a number", what);
            v.push_back(static_cast<double>(e));
        }
    } else {
        PERCEPT_THROW("{} must be a matrix or a sequence of numbers", what);
    }
    for (double x : v)
        if (!std::isfinite(x)) PERCEPT_THROW("{} holds a value that is not finite", what);
    return v;
}

int Integer(const cv::FileNode& node, const char* what) {
    if (!node.isInt()) PERCEPT_THROW("{} must be an integer", what);
    return static_cast<int>(node);
}

CameraInfo ReadOne(const std::filesystem::path& file, double unit_m) {
    RequireRegularFile(file, "calibration file");
    cv::FileStorage fs;
    try {
        if (!fs.open(file.string(), cv::FileStorage::READ | cv::FileStorage::FORMAT_AUTO))
            PERCEPT_THROW("cannot open it as an OpenCV YAML or XML file");
    } catch (const cv::Exception& e) {
        PERCEPT_THROW("not an OpenCV YAML or XML file: {}", e.msg);
    }
    std::string id = file.stem().string();
    if (cv::FileNode n = FirstOf(fs, {"camera_id", "name"}); !n.empty()) {
        if (!n.isString()) PERCEPT_THROW("camera_id must be a string");
        id = static_cast<std::string>(n);
    }
    const cv::FileNode k_node = FirstOf(fs, {"camera_matrix", "K", "M"});
    if (k_node.empty()) PERCEPT_THROW("camera {}: no camera_matrix (or K, M)", id);
    const std::vector<double> k = Numbers(k_node, "camera_matrix");
    if (k.size() != 9) PERCEPT_THROW("camera {}: camera_matrix must be 3x3", id);
    const Eigen::Matrix3d K = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data());
    if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
        PERCEPT_THROW("camera {}: camera_matrix must be [fx 0 cx; 0 fy cy; 0 0 1]", id);
    if (K(0, 1) != 0) PERCEPT_THROW("camera {}: a skewed camera_matrix is not supported", id);

    Intrinsics::Distortion d{};
    if (cv::FileNode n = FirstOf(fs, {"distortion_coefficients", "dist_coeffs", "D"}); !n.empty()) {
        const std::vector<double> dv = Numbers(n, "distortion_coefficients");
        if (dv.size() > d.size())
            PERCEPT_THROW("camera {}: {} distortion coefficients, at most {} (k1 k2 p1 p2 k3 k4 k5 k6)", id, dv.size(),
                          d.size());
        std::copy(dv.begin(), dv.end(), d.begin());
    }
    int w = 0, h = 0;
    if (cv::FileNode n = fs["image_size"]; !n.empty()) {
        const std::vector<double> s = Numbers(n, "image_size");
        if (s.size() != 2) PERCEPT_THROW("camera {}: image_size needs 2 values (width, height)", id);
        w = static_cast<int>(s[0]), h = static_cast<int>(s[1]);
    } else {
        if (fs["image_width"].empty() || fs["image_height"].empty())
            PERCEPT_THROW("camera {}: no image size (image_width and image_height, or image_size)", id);
        w = Integer(fs["image_width"], "image_width");
        h = Integer(fs["image_height"], "image_height");
    }

    Eigen::Matrix3d R;
    if (cv::FileNode n = fs["R"]; !n.empty()) {
        const std::vector<double> r = Numbers(n, "R");
        if (r.size() != 9) PERCEPT_THROW("camera {}: R must be 3x3", id);
        R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.data());
    } else if (cv::FileNode rv = fs["rvec"]; !rv.empty()) {
        const std::vector<double> r = Numbers(rv, "rvec");
        if (r.size() != 3) PERCEPT_THROW("camera {}: rvec needs 3 values", id);
        const Eigen::Vector3d axis(r[0], r[1], r[2]);
        const double angle = axis.norm();
        R = angle > 0 ? Eigen::AngleAxisd(angle, axis / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    } else {
        PERCEPT_THROW("camera {}: no pose (R or rvec, X_cam = R X_world + t)", id);
    }
    const cv::FileNode t_node = FirstOf(fs, {"T", "t", "tvec"});
    if (t_node.empty()) PERCEPT_THROW("camera {}: no translation (T, t or tvec)", id);
    const std::vector<double> t = Numbers(t_node, "T");
    if (t.size() != 3) PERCEPT_THROW("camera {}: T needs 3 values", id);
    return RgbCamera(id, "opencv", w, h, K, d, R, unit_m * Eigen::Vector3d(t[0], t[1], t[2]));
}

}  // namespace

NetworkInfo ReadOpenCvCalibration(const std::vector<std::filesystem::path>& files, double unit_m) {
    PERCEPT_ENSURE(!files.empty(), "no OpenCV calibration files given");
    PERCEPT_ENSURE(std::isfinite(unit_m) && unit_m > 0, "the translation unit must be positive, not {}", unit_m);
    NetworkInfo net;
    net.name = files.front().parent_path().filename().string();
    std::set<std::string> ids;
    for (const auto& file : files) {
        CameraInfo cam = NamingTheFile(file, [&] { return ReadOne(file, unit_m); });
        if (!ids.insert(cam.id).second) PERCEPT_THROW("{}: camera id '{}' is used twice", file.string(), cam.id);
        net.cameras.push_back(std::move(cam));
    }
    net.Validate();
    return net;
}

}  // namespace percept::io
