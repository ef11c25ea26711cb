#pragma once
/// The static world of a simulation: a room (floor, walls, ceiling), furniture and clutter, and
/// its occupancy map.

#include "percept/core/OccupancyGrid.hpp"
#include "percept/sim/Shapes.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace percept::sim {

/// A static object. `id` is its index + 1 in Scene::objects (0 means "no object").
struct SceneObject {
    std::string name;  ///< "floor", "wall", "table", ...
    Shape shape;       ///< world frame
    Material material;
    bool on_map = true;  ///< drawn into the occupancy map (walls, furniture; not floor/ceiling)
};

class Scene {
public:
    /// An empty rectangular room [0, size_x] x [0, size_y] with floor, ceiling and four walls
    /// 0.1 m thick just outside it. Preconditions: sizes and height > 0.
    static Scene Room(double size_x, double size_y, double height, const Material& walls,
                      const Material& floor);

    /// A box standing on the floor (or at `base_z`): footprint centre (x, y), size (width along
    /// its x, depth along its y, height), rotated by yaw about z.
    void AddBox(const std::string& name, const Eigen::Vector2d& xy, const Eigen::Vector3d& size,
                double yaw, const Material& m, double base_z = 0.0);
    /// Composite furniture: a table (top and four legs), a chair (seat, back, legs), a sofa
    /// (base, back, arms), all standing on the floor; `size` is the overall bounding box.
    void AddTable(const Eigen::Vector2d& xy, const Eigen::Vector3d& size, double yaw, const Material& m);
    void AddChair(const Eigen::Vector2d& xy, const Eigen::Vector3d& size, double yaw, const Material& m);
    void AddSofa(const Eigen::Vector2d& xy, const Eigen::Vector3d& size, double yaw, const Material& m);
    /// An ellipsoid resting on the floor (a bag, a ball, a pet-sized object); size = diameters.
    void AddBlob(const std::string& name, const Eigen::Vector2d& xy, const Eigen::Vector3d& size,
                 double yaw, const Material& m);

    const std::vector<SceneObject>& objects() const { return objects_; }
    double size_x() const { return size_x_; }
    double size_y() const { return size_y_; }
    double height() const { return height_; }

    /// The occupancy map (ROS convention): inside the room free, objects on the map occupied
    /// where they cover heights between 0.05 and 1.9 m; outside the walls unknown.
    OccupancyGrid Map(double resolution_m = 0.05) const;
    /// True when a disc of `clearance` around (x, y) is inside the room and clear of objects.
    bool IsFree(const Eigen::Vector2d& xy, double clearance) const;

private:
    void Add(const std::string& name, const Shape& s, const Material& m, bool on_map = true);
    std::vector<SceneObject> objects_;
    double size_x_ = 0, size_y_ = 0, height_ = 0;
};

}  // namespace percept::sim
