#include "percept/sim/Shapes.hpp"

#include <cmath>

namespace percept::sim {

void Shape::Bound(Eigen::Vector3f& centre, float& radius) const {
    switch (kind) {
        case ShapeKind::kCapsule:
            centre = 0.5f * (a + b);
            radius = 0.5f * (b - a).norm() + size.x();
            return;
        case ShapeKind::kEllipsoid:
            centre = a;
            radius = size.maxCoeff();
            return;
        case ShapeKind::kBox:
            centre = a;
            radius = size.norm();
            return;
    }
}

Shape Shape::Transformed(const Eigen::Isometry3f& T) const {
    Shape s = *this;
    s.a = T * a;
    s.b = T * b;
    s.rotation = T.linear() * rotation;
    return s;
}

Shape MakeCapsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius) {
    Shape s;
    s.kind = ShapeKind::kCapsule;
    s.a = a;
    s.b = b;
    s.size = Eigen::Vector3f(radius, 0, 0);
    return s;
}

Shape MakeEllipsoid(const Eigen::Vector3f& centre, const Eigen::Matrix3f& rotation,
                    const Eigen::Vector3f& radii) {
    Shape s;
    s.kind = ShapeKind::kEllipsoid;
    s.a = centre;
    s.rotation = rotation;
    s.size = radii;
    return s;
}

Shape MakeBox(const Eigen::Vector3f& centre, const Eigen::Matrix3f& rotation,
              const Eigen::Vector3f& half_extents) {
    Shape s;
    s.kind = ShapeKind::kBox;
    s.a = centre;
    s.rotation = rotation;
    s.size = half_extents;
    return s;
}

namespace {

// Capsule: the infinite cylinder about a-b clipped to the segment, then the end spheres.
float IntersectCapsule(const Shape& s, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                       float near, Eigen::Vector3f& n) {
    const float r = s.size.x();
    const Eigen::Vector3f ba = s.b - s.a, oa = o - s.a;
    const float baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa),
                oaoa = oa.dot(oa);
    const float qa = baba - bard * bard;
    const float qb = baba * rdoa - baoa * bard;
    const float qc = baba * oaoa - baoa * baoa - r * r * baba;
    const float h = qb * qb - qa * qc;
    if (h < 0.0f) return -1.0f;
    if (qa > 1e-12f) {
        const float t = (-qb - std::sqrt(h)) / qa;
        const float y = baoa + t * bard;
        if (y > 0.0f && y < baba && t > near) {
            const Eigen::Vector3f p = o + t * d;
            const Eigen::Vector3f axis_point = s.a + ba * (y / baba);
            n = (p - axis_point) / r;
            return t;
        }
    }
    // End caps: the sphere at the end the ray meets first.
    float best = -1.0f;
    for (const Eigen::Vector3f* c : {&s.a, &s.b}) {
        const Eigen::Vector3f oc = o - *c;
        const float b = d.dot(oc);
        const float cc = oc.dot(oc) - r * r;
        const float hh = b * b - cc;
        if (hh < 0.0f) continue;
        const float t = -b - std::sqrt(hh);
        if (t > near && (best < 0.0f || t < best)) {
            best = t;
            n = (o + t * d - *c) / r;
        }
    }
    return best;
}

float IntersectEllipsoid(const Shape& s, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                         float near, Eigen::Vector3f& n) {
    const Eigen::Vector3f inv = s.size.cwiseInverse();
    const Eigen::Vector3f ol = (s.rotation.transpose() * (o - s.a)).cwiseProduct(inv);
    const Eigen::Vector3f dl = (s.rotation.transpose() * d).cwiseProduct(inv);
    const float qa = dl.dot(dl), qb = ol.dot(dl), qc = ol.dot(ol) - 1.0f;
    const float h = qb * qb - qa * qc;
    if (h < 0.0f) return -1.0f;
    const float t = (-qb - std::sqrt(h)) / qa;
    if (t <= near) return -1.0f;
    const Eigen::Vector3f pl = ol + t * dl;  // on the unit sphere
    n = (s.rotation * pl.cwiseProduct(inv)).normalized();
    return t;
}

float IntersectBox(const Shape& s, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float near,
                   Eigen::Vector3f& n) {
    const Eigen::Vector3f ol = s.rotation.transpose() * (o - s.a);
    const Eigen::Vector3f dl = s.rotation.transpose() * d;
    float t_enter = -1e30f, t_exit = 1e30f;
    int axis = -1;
    float sign = 1.0f;
    for (int i = 0; i < 3; ++i) {
        if (std::abs(dl[i]) < 1e-12f) {
            if (std::abs(ol[i]) > s.size[i]) return -1.0f;
            continue;
        }
        const float inv = 1.0f / dl[i];
        float t0 = (-s.size[i] - ol[i]) * inv, t1 = (s.size[i] - ol[i]) * inv;
        float face_sign = -1.0f;
        if (t0 > t1) {
            std::swap(t0, t1);
            face_sign = 1.0f;
        }
        if (t0 > t_enter) {
            t_enter = t0;
            axis = i;
            sign = face_sign;
        }
        t_exit = std::min(t_exit, t1);
        if (t_enter > t_exit) return -1.0f;
    }
    if (axis < 0 || t_enter <= near) return -1.0f;  // inside the box or behind: not seen
    Eigen::Vector3f nl = Eigen::Vector3f::Zero();
    nl[axis] = sign;
    n = s.rotation * nl;
    return t_enter;
}

}  // namespace

float Intersect(const Shape& s, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float near,
                Eigen::Vector3f& n) {
    switch (s.kind) {
        case ShapeKind::kCapsule: return IntersectCapsule(s, o, d, near, n);
        case ShapeKind::kEllipsoid: return IntersectEllipsoid(s, o, d, near, n);
        case ShapeKind::kBox: return IntersectBox(s, o, d, near, n);
    }
    return -1.0f;
}

}  // namespace percept::sim
