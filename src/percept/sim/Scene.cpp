#include "percept/sim/Scene.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace percept::sim {

namespace {

Eigen::Matrix3f Yaw(double yaw) {
    return Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ()).toRotationMatrix();
}

// Does the shape cover the floor point (x, y) somewhere between z0 and z1?
bool Covers(const Shape& s, const Eigen::Vector2d& p, double z0, double z1) {
    const Eigen::Vector3f q(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.f);
    if (s.kind == ShapeKind::kBox) {
        const Eigen::Vector3f lo = s.a - s.rotation.cwiseAbs() * s.size;
        const Eigen::Vector3f hi = s.a + s.rotation.cwiseAbs() * s.size;
        if (hi.z() < z0 || lo.z() > z1) return false;
        Eigen::Vector3f l = s.rotation.transpose() * (q - s.a);
        return std::abs(l.x()) <= s.size.x() && std::abs(l.y()) <= s.size.y();
    }
    if (s.kind == ShapeKind::kEllipsoid) {
        if (s.a.z() + s.size.z() < z0 || s.a.z() - s.size.z() > z1) return false;
        Eigen::Vector3f l = s.rotation.transpose() * (q - s.a);
        const float u = l.x() / s.size.x(), v = l.y() / s.size.y();
        return u * u + v * v <= 1.f;
    }
    return false;
}

}  // namespace

Scene Scene::Room(double sx, double sy, double h, const Material& walls, const Material& floor) {
    PERCEPT_ENSURE(sx > 0.5 && sy > 0.5 && h > 1.5, "room {}x{}x{} m is too small", sx, sy, h);
    Scene s;
    s.size_x_ = sx;
    s.size_y_ = sy;
    s.height_ = h;
    const float x = static_cast<float>(sx), y = static_cast<float>(sy), z = static_cast<float>(h);
    const Eigen::Matrix3f I = Eigen::Matrix3f::Identity();
    const float t = 0.05f;  // half thickness
    s.Add("floor", MakeBox({x / 2, y / 2, -t}, I, {x / 2 + 2 * t, y / 2 + 2 * t, t}), floor, false);
    s.Add("ceiling", MakeBox({x / 2, y / 2, z + t}, I, {x / 2 + 2 * t, y / 2 + 2 * t, t}), walls, false);
    s.Add("wall", MakeBox({-t, y / 2, z / 2}, I, {t, y / 2 + 2 * t, z / 2}), walls);
    s.Add("wall", MakeBox({x + t, y / 2, z / 2}, I, {t, y / 2 + 2 * t, z / 2}), walls);
    s.Add("wall", MakeBox({x / 2, -t, z / 2}, I, {x / 2, t, z / 2}), walls);
    s.Add("wall", MakeBox({x / 2, y + t, z / 2}, I, {x / 2, t, z / 2}), walls);
    return s;
}

void Scene::Add(const std::string& name, const Shape& shape, const Material& m, bool on_map) {
    objects_.push_back({name, shape, m, on_map});
}

void Scene::AddBox(const std::string& name, const Eigen::Vector2d& xy, const Eigen::Vector3d& size,
                   double yaw, const Material& m, double base_z) {
    PERCEPT_ENSURE((size.array() > 0).all(), "{} size must be positive", name);
    const Eigen::Vector3f half = (0.5 * size).cast<float>();
    Add(name,
        MakeBox(Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                                static_cast<float>(base_z) + half.z()),
                Yaw(yaw), half),
        m);
}

void Scene::AddTable(const Eigen::Vector2d& xy, const Eigen::Vector3d& size, double yaw,
                     const Material& m) {
    const double top = 0.04, leg = 0.05;
    AddBox("table", xy, {size.x(), size.y(), top}, yaw, m, size.z() - top);
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
    for (int sx : {-1, 1}) {
        for (int sy : {-1, 1}) {
            const Eigen::Vector2d off(sx * (size.x() / 2 - leg), sy * (size.y() / 2 - leg));
            AddBox("table", xy + R * off, {leg, leg, size.z() - top}, yaw, m);
        }
    }
}

void Scene::AddChair(const Eigen::Vector2d& xy, const Eigen::Vector3d& size, double yaw,
                     const Material& m) {
    const double seat_h = 0.45, seat_t = 0.05, leg = 0.04, back_t = 0.05;
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
    AddBox("chair", xy, {size.x(), size.y(), seat_t}, yaw, m, seat_h - seat_t);
    AddBox("chair", xy + R * Eigen::Vector2d(-(size.x() - back_t) / 2, 0),
           {back_t, size.y(), size.z() - seat_h}, yaw, m, seat_h);
    for (int sx : {-1, 1}) {
        for (int sy : {-1, 1}) {
            const Eigen::Vector2d off(sx * (size.x() / 2 - leg), sy * (size.y() / 2 - leg));
            AddBox("chair", xy + R * off, {leg, leg, seat_h - seat_t}, yaw, m);
        }
    }
}

void Scene::AddSofa(const Eigen::Vector2d& xy, const Eigen::Vector3d& size, double yaw,
                    const Material& m) {
    const double base_h = 0.42, back_t = 0.2, arm_w = 0.18, arm_h = 0.62;
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
    AddBox("sofa", xy, {size.x(), size.y(), base_h}, yaw, m);
    AddBox("sofa", xy + R * Eigen::Vector2d(-(size.x() - back_t) / 2, 0),
           {back_t, size.y(), size.z()}, yaw, m);
    for (int sy : {-1, 1}) {
        AddBox("sofa", xy + R * Eigen::Vector2d(0, sy * (size.y() - arm_w) / 2),
               {size.x(), arm_w, arm_h}, yaw, m);
    }
}

void Scene::AddBlob(const std::string& name, const Eigen::Vector2d& xy, const Eigen::Vector3d& size,
                    double yaw, const Material& m) {
    PERCEPT_ENSURE((size.array() > 0).all(), "{} size must be positive", name);
    const Eigen::Vector3f r = (0.5 * size).cast<float>();
    Add(name,
        MakeEllipsoid(Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()), r.z()),
                      Yaw(yaw), r),
        m);
}

OccupancyGrid Scene::Map(double resolution_m) const {
    const double margin = 0.5;
    const int w = static_cast<int>(std::ceil((size_x_ + 2 * margin) / resolution_m));
    const int h = static_cast<int>(std::ceil((size_y_ + 2 * margin) / resolution_m));
    OccupancyGrid grid(w, h, resolution_m, Eigen::Vector3d(-margin, -margin, 0));
    for (int cy = 0; cy < h; ++cy) {
        for (int cx = 0; cx < w; ++cx) {
            const Eigen::Vector2d c = grid.CellCenter(cx, cy);
            const bool inside = c.x() >= 0 && c.y() >= 0 && c.x() <= size_x_ && c.y() <= size_y_;
            std::int8_t v = inside ? 0 : OccupancyGrid::kUnknown;
            for (const SceneObject& o : objects_) {
                if (o.on_map && Covers(o.shape, c, 0.05, 1.9)) {
                    v = 100;
                    break;
                }
            }
            grid.at(cx, cy) = v;
        }
    }
    return grid;
}

bool Scene::IsFree(const Eigen::Vector2d& xy, double clearance) const {
    if (xy.x() < clearance || xy.y() < clearance || xy.x() > size_x_ - clearance ||
        xy.y() > size_y_ - clearance) {
        return false;
    }
    for (int k = 0; k < 9; ++k) {
        const double a = k * 0.785398;
        const Eigen::Vector2d p = k == 8 ? xy : xy + clearance * Eigen::Vector2d(std::cos(a), std::sin(a));
        for (const SceneObject& o : objects_) {
            if (o.on_map && Covers(o.shape, p, 0.05, 1.9)) return false;
        }
    }
    return true;
}

}  // namespace percept::sim
