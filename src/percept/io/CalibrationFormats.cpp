#include "percept/io/CalibrationFormats.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"
#include "percept/io/internal/CalibrationCommon.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace percept::io {
namespace {

nlohmann::json ParseFile(const std::filesystem::path& file) {
    RequireRegularFile(file, "calibration file");
    std::ifstream in(file);
    if (!in) PERCEPT_THROW("cannot open {}", file.string());
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        PERCEPT_THROW("{}: not valid JSON: {}", file.string(), e.what());
    }
}

Eigen::Matrix3d Matrix3(const nlohmann::json& j, const std::string& camera, const char* what) {
    Eigen::Matrix3d m;
    if (j.is_array() && j.size() == 9) {
        for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = j.at(static_cast<std::size_t>(i)).get<double>();
    } else if (j.is_array() && j.size() == 3) {
        for (int r = 0; r < 3; ++r) {
            const auto& row = j.at(static_cast<std::size_t>(r));
            if (!row.is_array() || row.size() != 3) PERCEPT_THROW("camera {}: {} must be 3x3", camera, what);
            for (int c = 0; c < 3; ++c) m(r, c) = row.at(static_cast<std::size_t>(c)).get<double>();
        }
    } else {
        PERCEPT_THROW("camera {}: {} must be 3x3 (or 9 values)", camera, what);
    }
    return m;
}

}  // namespace

void CheckRotation(const Eigen::Matrix3d& R, const std::string& camera) {
    if (!R.allFinite() || std::abs(R.determinant() - 1.0) > 1e-3 ||
        !(R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-3))
        PERCEPT_THROW("camera {}: R is not a rotation", camera);
}

CameraInfo RgbCamera(const std::string& id, const std::string& sensor, int w, int h, const Eigen::Matrix3d& K,
                     const Intrinsics::Distortion& d, const Eigen::Matrix3d& R_cam_world,
                     const Eigen::Vector3d& t_cam_world) {
    if (w <= 0 || h <= 0) PERCEPT_THROW("camera {}: the image size must be positive", id);
    if (!(K(0, 0) > 0 && K(1, 1) > 0) || !K.allFinite())
        PERCEPT_THROW("camera {}: K needs positive, finite focal lengths", id);
    if (!t_cam_world.allFinite()) PERCEPT_THROW("camera {}: t is not finite", id);
    CheckRotation(R_cam_world, id);
    CameraInfo cam;
    cam.id = id;
    cam.sensor = sensor;
    cam.has_depth = false;
    cam.has_color = true;
    cam.color = Intrinsics(w, h, K(0, 0), K(1, 1), K(0, 2), K(1, 2), d);
    Isometry3d T_cam_world = Isometry3d::Identity();
    T_cam_world.linear() = R_cam_world;
    T_cam_world.translation() = t_cam_world;
    cam.T_world_cam = T_cam_world.inverse();
    return cam;
}

NetworkInfo ReadShelfCalibration(const std::filesystem::path& file) {
    const nlohmann::json j = ParseFile(file);
    return NamingTheFile(file, [&] {
        NetworkInfo net;
        net.name = file.parent_path().filename().string();
        if (!j.is_object() || j.empty()) PERCEPT_THROW("no cameras (an object of camera ids)");
        for (const auto& [id, c] : j.items()) {
            const auto K = c.at("K").get<std::vector<double>>();
            const auto RT = c.at("RT").get<std::vector<double>>();
            const auto size = c.at("imgSize").get<std::vector<int>>();
            if (K.size() != 9 || RT.size() != 12 || size.size() != 2)
                PERCEPT_THROW("camera {}: K needs 9 values, RT 12 and imgSize 2", id);
            Eigen::Matrix3d Km, R;
            Eigen::Vector3d t;
            for (int r = 0; r < 3; ++r) {
                for (int col = 0; col < 3; ++col) {
                    Km(r, col) = K[static_cast<std::size_t>(3 * r + col)];
                    R(r, col) = RT[static_cast<std::size_t>(4 * r + col)];
                }
                t[r] = RT[static_cast<std::size_t>(4 * r + 3)];
            }
            CameraInfo cam = RgbCamera(id, "shelf", size[0], size[1], Km, {}, R, t);
            cam.rate_hz = 25.0;
            net.cameras.push_back(std::move(cam));
        }
        net.Validate();
        return net;
    });
}

NetworkInfo ReadPanopticCalibration(const std::filesystem::path& file, const std::vector<std::string>& types) {
    const nlohmann::json j = ParseFile(file);
    // Panoptic's world (y down, centimetres) -> percept's (z up, metres): p = A q / 100.
    Eigen::Matrix3d A;
    A << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    return NamingTheFile(file, [&] {
        NetworkInfo net;
        net.name = file.stem().string();
        for (const auto& c : j.at("cameras")) {
            const std::string name = c.at("name").get<std::string>();
            const std::string type = c.value("type", std::string());
            if (!types.empty() && std::find(types.begin(), types.end(), type) == types.end()) continue;
            const auto res = c.at("resolution").get<std::vector<int>>();
            if (res.size() != 2) PERCEPT_THROW("camera {}: resolution needs 2 values", name);
            const Eigen::Matrix3d K = Matrix3(c.at("K"), name, "K");
            const Eigen::Matrix3d R = Matrix3(c.at("R"), name, "R");
            const auto& tj = c.at("t");
            Eigen::Vector3d t;
            if (!tj.is_array() || tj.size() != 3) PERCEPT_THROW("camera {}: t needs 3 values", name);
            for (int i = 0; i < 3; ++i) {
                const auto& v = tj.at(static_cast<std::size_t>(i));
                t[i] = v.is_array() ? v.at(0).get<double>() : v.get<double>();
            }
            Intrinsics::Distortion d{};
            if (c.contains("distCoef")) {
                const auto dc = c["distCoef"].get<std::vector<double>>();
                if (dc.size() > d.size()) PERCEPT_THROW("camera {}: distCoef has {} values, at most 8", name, dc.size());
                std::copy(dc.begin(), dc.end(), d.begin());
            }
            // X_cam = R X_pan + t (cm), X_pan = 100 Aᵀ X_world: X_cam_m = (R Aᵀ) X_world + t / 100.
            std::string id = name;
            std::replace_if(
                id.begin(), id.end(),
                [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_'; }, '_');
            net.cameras.push_back(RgbCamera(id, "panoptic-" + (type.empty() ? std::string("camera") : type), res[0],
                                            res[1], K, d, R * A.transpose(), t / 100.0));
        }
        if (net.cameras.empty()) PERCEPT_THROW("no cameras{}", types.empty() ? "" : " of the types asked for");
        net.Validate();
        return net;
    });
}

}  // namespace percept::io
