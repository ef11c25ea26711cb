#pragma once
/// Geometric primitives the simulator renders, and their ray intersections.
///
/// Rays start at the camera centre; all intersection routines take a unit direction and return
/// the distance along it (or a negative value for no hit) and the outward surface normal.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

namespace percept::sim {

/// Surface appearance.
struct Material {
    Eigen::Vector3f albedo = Eigen::Vector3f(0.6f, 0.6f, 0.6f);  ///< RGB reflectance in [0, 1]
    float ir_albedo = 0.5f;  ///< reflectance at the depth sensor's infrared wavelength
    bool glass = false;      ///< transparent: depth sensors often see through it
};

enum class ShapeKind : std::uint8_t { kCapsule, kEllipsoid, kBox };

/// One primitive in some frame. Capsule: segment a-b with radius. Ellipsoid: centre, rotation,
/// radii. Box: centre, rotation, half extents.
struct Shape {
    ShapeKind kind = ShapeKind::kBox;
    Eigen::Vector3f a = Eigen::Vector3f::Zero();  ///< capsule end, or ellipsoid/box centre
    Eigen::Vector3f b = Eigen::Vector3f::Zero();  ///< capsule other end
    Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  ///< ellipsoid/box axes (columns)
    Eigen::Vector3f size = Eigen::Vector3f::Zero();  ///< capsule: radius in x; radii; half extents

    /// A sphere that contains the shape: centre and radius.
    void Bound(Eigen::Vector3f& centre, float& radius) const;
    /// The same shape with every point mapped by T.
    Shape Transformed(const Eigen::Isometry3f& T) const;
};

Shape MakeCapsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius);
Shape MakeEllipsoid(const Eigen::Vector3f& centre, const Eigen::Matrix3f& rotation,
                    const Eigen::Vector3f& radii);
Shape MakeBox(const Eigen::Vector3f& centre, const Eigen::Matrix3f& rotation,
              const Eigen::Vector3f& half_extents);

/// Distance along the unit ray `dir` from `origin` to the first hit in front of it (> near), or
/// -1. Fills the unit outward normal at the hit.
float Intersect(const Shape& s, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                float near, Eigen::Vector3f& normal);

}  // namespace percept::sim
