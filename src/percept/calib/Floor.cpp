#include "percept/calib/Floor.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace percept::calib {

Isometry3d WorldFromFloors(const std::vector<CameraFloor>& floors, const Isometry3d& T_ref_reference) {
    PERCEPT_ENSURE(!floors.empty(), "no camera saw the floor in its depth");
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (const auto& f : floors) normal += f.T_ref_cam.linear() * f.floor_cam.normal.normalized();
    normal.normalize();
    double offset = 0;  // the common plane: normal . p + offset = 0 in the reference frame
    for (const auto& f : floors) {
        const Eigen::Vector3d on_floor = f.T_ref_cam * (-f.floor_cam.d * f.floor_cam.normal.normalized());
        offset += -normal.dot(on_floor);
    }
    offset /= static_cast<double>(floors.size());
    const Eigen::Vector3d centre = T_ref_reference.translation();
    const Eigen::Vector3d origin = centre - (normal.dot(centre) + offset) * normal;
    Eigen::Vector3d x = T_ref_reference.linear().col(2);
    x -= x.dot(normal) * normal;
    PERCEPT_ENSURE(x.norm() > 1e-3, "the reference camera looks straight down: the floor gives the world no heading");
    x.normalize();
    Isometry3d T_ref_world = Isometry3d::Identity();
    T_ref_world.linear().col(0) = x;
    T_ref_world.linear().col(1) = normal.cross(x);
    T_ref_world.linear().col(2) = normal;
    T_ref_world.translation() = origin;
    return T_ref_world.inverse();
}

FloorResidual FloorResidualOf(const Isometry3d& T_world_cam, const detect::Plane& floor_cam) {
    const detect::Plane calibrated = detect::Plane::FromCalibration(T_world_cam);
    FloorResidual r;
    r.tilt_deg = std::acos(std::clamp(calibrated.normal.dot(floor_cam.normal.normalized()), -1.0, 1.0)) * 180 / M_PI;
    r.height_mm = (floor_cam.d - calibrated.d) * 1000;
    return r;
}

Isometry3d LevelOnFloor(const Isometry3d& T_world_cam, const detect::Plane& floor_cam) {
    const Eigen::Vector3d up = (T_world_cam.linear() * floor_cam.normal).normalized();
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ());
    Isometry3d out = T_world_cam;
    out.linear() = (q * Eigen::Quaterniond(T_world_cam.linear())).normalized().toRotationMatrix();
    out.translation().z() = floor_cam.d;
    return out;
}

std::optional<detect::Plane> MedianPlane(const std::vector<detect::Plane>& planes, std::size_t min_frames) {
    if (planes.size() < std::max<std::size_t>(1, min_frames)) return std::nullopt;
    detect::Plane p;
    std::vector<double> v(planes.size());
    for (int k = 0; k < 4; ++k) {
        for (std::size_t i = 0; i < planes.size(); ++i) v[i] = k < 3 ? planes[i].normal(k) : planes[i].d;
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        (k < 3 ? p.normal(k) : p.d) = v[v.size() / 2];
    }
    p.normal.normalize();
    return p;
}

}  // namespace percept::calib
