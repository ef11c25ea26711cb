#pragma once
/// Ray casting of shapes into per-pixel buffers for one camera (depth along the optical axis,
/// incidence, appearance, body-part and person labels, object ids).
///
/// Each shape is transformed into the camera frame and tested only against the rays inside the
/// projection of its bounding sphere, so the cost grows with the screen area a shape covers,
/// not with the image size times the number of shapes. Static scenery of a fixed camera is
/// rendered once and reused (see Simulator).

#include "percept/core/Intrinsics.hpp"
#include "percept/sim/Shapes.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <span>
#include <vector>

namespace percept::sim {

/// Something to draw: a shape in the world frame with its appearance and labels.
struct Drawable {
    Shape shape;
    Eigen::Vector3f albedo = Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    float ir_albedo = 0.5f;
    bool glass = false;
    std::uint8_t label = 0;        ///< body part (0: not a person)
    std::uint8_t right_label = 0;  ///< ellipsoids: the label of the half with local y < 0
    std::uint8_t end_label = 0;    ///< capsules: the label near end b
    float end_radius = 0.0f;
    bool has_top = false;          ///< ellipsoids: a cap of another albedo (hair)
    Eigen::Vector3f top_albedo = Eigen::Vector3f::Zero();
    std::uint8_t person = 0;       ///< person index + 1 (0: none)
    std::uint16_t object = 0;      ///< scene object id (0: none)
};

/// Per-pixel results. z == 0: nothing hit within range.
struct RenderBuffers {
    int width = 0, height = 0;
    std::vector<float> z;           ///< depth along the optical axis (m)
    std::vector<float> cos_incidence;
    std::vector<float> ir_albedo;
    std::vector<float> shade;       ///< diffuse lighting factor in [0, 1]
    std::vector<std::uint8_t> rgb;  ///< albedo (3 per pixel, 0..255), before lighting
    std::vector<std::uint8_t> label, person;
    std::vector<std::uint16_t> object;
    std::vector<float> glass_z;     ///< nearest glass surface (0: none)

    void Reset(int w, int h);
    std::size_t size() const { return z.size(); }
};

/// The unit ray directions of a camera's pixels (precomputed once per camera).
class RayTable {
public:
    explicit RayTable(const Intrinsics& k);
    const Intrinsics& intrinsics() const { return k_; }
    const Eigen::Vector3f& dir(std::size_t i) const { return dir_[i]; }
    float dir_z(std::size_t i) const { return dir_[i].z(); }

private:
    Intrinsics k_;
    std::vector<Eigen::Vector3f> dir_;
};

struct RenderOptions {
    float near_m = 0.05f;
    /// Light direction in the world (towards the light), for color shading.
    Eigen::Vector3f light_world = Eigen::Vector3f(0.3f, 0.2f, 1.0f).normalized();
    /// Test every shape against every pixel (the naive baseline the benchmark compares with).
    bool no_culling = false;
};

/// Draws `items` into `out` (which must be Reset to the camera size) with a z-test.
/// `T_cam_world` maps world points into the camera frame.
void Render(const RayTable& rays, const Eigen::Isometry3f& T_cam_world,
            std::span<const Drawable> items, RenderBuffers& out, const RenderOptions& options = {});

}  // namespace percept::sim
