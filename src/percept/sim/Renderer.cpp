#include "percept/sim/Renderer.hpp"

#include <algorithm>
#include <cmath>

namespace percept::sim {

void RenderBuffers::Reset(int w, int h) {
    width = w;
    height = h;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    z.assign(n, 0.0f);
    cos_incidence.assign(n, 0.0f);
    ir_albedo.assign(n, 0.0f);
    shade.assign(n, 0.0f);
    rgb.assign(3 * n, 0);
    label.assign(n, 0);
    person.assign(n, 0);
    object.assign(n, 0);
    glass_z.assign(n, 0.0f);
}

RayTable::RayTable(const Intrinsics& k) : k_(k) {
    dir_.resize(static_cast<std::size_t>(k.width()) * k.height());
    for (int y = 0; y < k.height(); ++y) {
        for (int x = 0; x < k.width(); ++x) {
            const Eigen::Vector2d n = k.Normalize(Eigen::Vector2d(x, y));
            dir_[static_cast<std::size_t>(y) * k.width() + x] =
                Eigen::Vector3d(n.x(), n.y(), 1.0).normalized().cast<float>();
        }
    }
}

namespace {

struct Rect {
    int x0, y0, x1, y1;  // inclusive-exclusive
};

// Screen rectangle covering the projection of a bounding sphere; the whole image when the
// sphere reaches behind the near plane.
Rect ScreenRect(const Intrinsics& k, const Eigen::Vector3f& c, float r, float near, bool all) {
    const Rect full{0, 0, k.width(), k.height()};
    if (all || c.z() - r <= near) return full;
    double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30;
    for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner(c.x() + ((i & 1) ? r : -r), c.y() + ((i & 2) ? r : -r),
                                     c.z() + ((i & 4) ? r : -r));
        const Eigen::Vector2d px = k.Project(corner);
        u0 = std::min(u0, px.x());
        u1 = std::max(u1, px.x());
        v0 = std::min(v0, px.y());
        v1 = std::max(v1, px.y());
    }
    if (k.HasDistortion()) {  // distortion can bend the outline outwards: widen the margin
        const double m = 0.05 * std::max(u1 - u0, v1 - v0) + 2;
        u0 -= m, u1 += m, v0 -= m, v1 += m;
    }
    Rect rect{static_cast<int>(std::floor(u0)) - 1, static_cast<int>(std::floor(v0)) - 1,
              static_cast<int>(std::ceil(u1)) + 2, static_cast<int>(std::ceil(v1)) + 2};
    rect.x0 = std::clamp(rect.x0, 0, k.width());
    rect.x1 = std::clamp(rect.x1, 0, k.width());
    rect.y0 = std::clamp(rect.y0, 0, k.height());
    rect.y1 = std::clamp(rect.y1, 0, k.height());
    return rect;
}

// A shape in the camera frame with the per-shape terms of its ray intersection precomputed:
// every ray starts at the camera centre, so only the terms with the direction vary per pixel.
struct Prepared {
    ShapeKind kind;
    Shape s;
    // Capsule.
    Eigen::Vector3f ba;
    float baba = 0, baoa = 0, oaoa = 0, r2 = 0, inv_r = 0;
    float cap_a = 0, cap_b = 0;  // |a|^2 - r^2, |b|^2 - r^2
    // Ellipsoid / box: the ray origin in the shape's scaled local frame, and the map for d.
    Eigen::Vector3f ol;
    Eigen::Matrix3f to_local;
    float qc = 0;
};

Prepared Prepare(const Shape& s) {
    Prepared p;
    p.kind = s.kind;
    p.s = s;
    switch (s.kind) {
        case ShapeKind::kCapsule: {
            const float r = s.size.x();
            p.ba = s.b - s.a;
            p.baba = p.ba.dot(p.ba);
            p.baoa = -p.ba.dot(s.a);
            p.oaoa = s.a.dot(s.a);
            p.r2 = r * r;
            p.inv_r = 1.0f / r;
            p.cap_a = s.a.squaredNorm() - p.r2;
            p.cap_b = s.b.squaredNorm() - p.r2;
            break;
        }
        case ShapeKind::kEllipsoid: {
            const Eigen::Vector3f inv = s.size.cwiseInverse();
            p.to_local = inv.asDiagonal() * s.rotation.transpose();
            p.ol = p.to_local * (-s.a);
            p.qc = p.ol.dot(p.ol) - 1.0f;
            break;
        }
        case ShapeKind::kBox:
            p.to_local = s.rotation.transpose();
            p.ol = p.to_local * (-s.a);
            break;
    }
    return p;
}

// Distance along the unit ray d to the first hit beyond `near`, or -1 (no normal computed).
inline float Hit(const Prepared& p, const Eigen::Vector3f& d, float near) {
    switch (p.kind) {
        case ShapeKind::kCapsule: {
            const float bard = p.ba.dot(d);
            const float rdoa = -d.dot(p.s.a);
            const float qa = p.baba - bard * bard;
            const float qb = p.baba * rdoa - p.baoa * bard;
            const float qc = p.baba * p.oaoa - p.baoa * p.baoa - p.r2 * p.baba;
            const float h = qb * qb - qa * qc;
            if (h < 0.0f) return -1.0f;
            if (qa > 1e-12f) {
                const float t = (-qb - std::sqrt(h)) / qa;
                const float y = p.baoa + t * bard;
                if (y > 0.0f && y < p.baba) return t > near ? t : -1.0f;
            }
            float best = -1.0f;
            const float bb[2] = {-d.dot(p.s.a), -d.dot(p.s.b)};
            const float cc[2] = {p.cap_a, p.cap_b};
            for (int k = 0; k < 2; ++k) {
                const float hh = bb[k] * bb[k] - cc[k];
                if (hh < 0.0f) continue;
                const float t = -bb[k] - std::sqrt(hh);
                if (t > near && (best < 0.0f || t < best)) best = t;
            }
            return best;
        }
        case ShapeKind::kEllipsoid: {
            const Eigen::Vector3f dl = p.to_local * d;
            const float qa = dl.dot(dl), qb = p.ol.dot(dl);
            const float h = qb * qb - qa * p.qc;
            if (h < 0.0f) return -1.0f;
            const float t = (-qb - std::sqrt(h)) / qa;
            return t > near ? t : -1.0f;
        }
        case ShapeKind::kBox: {
            const Eigen::Vector3f dl = p.to_local * d;
            float t_enter = -1e30f, t_exit = 1e30f;
            for (int i = 0; i < 3; ++i) {
                if (std::abs(dl[i]) < 1e-12f) {
                    if (std::abs(p.ol[i]) > p.s.size[i]) return -1.0f;
                    continue;
                }
                const float inv = 1.0f / dl[i];
                float t0 = (-p.s.size[i] - p.ol[i]) * inv, t1 = (p.s.size[i] - p.ol[i]) * inv;
                if (t0 > t1) std::swap(t0, t1);
                t_enter = std::max(t_enter, t0);
                t_exit = std::min(t_exit, t1);
                if (t_enter > t_exit) return -1.0f;
            }
            return t_enter > near ? t_enter : -1.0f;
        }
    }
    return -1.0f;
}

// Screen rectangle of a shape: for capsules the union of its two end spheres (much tighter
// than one sphere around a long limb), else its bounding sphere.
Rect ShapeRect(const Intrinsics& k, const Shape& s, float near, bool all) {
    if (s.kind != ShapeKind::kCapsule) {
        Eigen::Vector3f c;
        float r;
        s.Bound(c, r);
        return ScreenRect(k, c, r, near, all);
    }
    const Rect a = ScreenRect(k, s.a, s.size.x(), near, all);
    const Rect b = ScreenRect(k, s.b, s.size.x(), near, all);
    return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

}  // namespace

void Render(const RayTable& rays, const Eigen::Isometry3f& T_cam_world,
            std::span<const Drawable> items, RenderBuffers& out, const RenderOptions& options) {
    const Intrinsics& k = rays.intrinsics();
    const int w = k.width();
    const Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    const Eigen::Vector3f light = T_cam_world.linear() * options.light_world;
    for (const Drawable& item : items) {
        const Shape s = item.shape.Transformed(T_cam_world);
        Eigen::Vector3f c;
        float r;
        s.Bound(c, r);
        if (c.z() + r <= options.near_m) continue;  // entirely behind the camera
        const Rect rect = ShapeRect(k, s, options.near_m, options.no_culling);
        const Prepared prep = Prepare(s);
        for (int y = rect.y0; y < rect.y1; ++y) {
            for (int x = rect.x0; x < rect.x1; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * w + x;
                const Eigen::Vector3f& d = rays.dir(i);
                const float t = Hit(prep, d, options.near_m);
                if (t <= 0.0f) continue;
                const float z = t * d.z();
                if (item.glass) {
                    if (out.glass_z[i] == 0.0f || z < out.glass_z[i]) out.glass_z[i] = z;
                    continue;
                }
                if (out.z[i] != 0.0f && z >= out.z[i]) continue;
                Eigen::Vector3f n;
                Intersect(s, origin, d, options.near_m, n);  // the normal, for the nearest hit only
                out.z[i] = z;
                out.cos_incidence[i] = std::abs(n.dot(d));
                out.ir_albedo[i] = item.ir_albedo;
                out.shade[i] = 0.35f + 0.45f * std::max(0.0f, n.dot(light)) +
                               0.2f * std::abs(n.dot(d));
                out.person[i] = item.person;
                out.object[i] = item.object;
                std::uint8_t label = item.label;
                Eigen::Vector3f albedo = item.albedo;
                if (item.right_label != 0 || item.has_top) {
                    const Eigen::Vector3f local = s.rotation.transpose() * (t * d - s.a);
                    if (item.right_label != 0 && local.y() < 0.0f) label = item.right_label;
                    if (item.has_top && local.z() > 0.3f * s.size.z() && local.x() < 0.6f * s.size.x()) {
                        albedo = item.top_albedo;
                    }
                } else if (item.end_label != 0) {
                    const Eigen::Vector3f ab = s.b - s.a;
                    const float along = (t * d - s.a).dot(ab) / ab.squaredNorm();
                    if ((1.0f - along) * ab.norm() < item.end_radius) label = item.end_label;
                }
                out.label[i] = label;
                for (int ch = 0; ch < 3; ++ch) {
                    out.rgb[3 * i + ch] =
                        static_cast<std::uint8_t>(std::clamp(albedo[ch], 0.0f, 1.0f) * 255.0f + 0.5f);
                }
            }
        }
    }
}

}  // namespace percept::sim
