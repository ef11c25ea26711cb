#pragma once
/// A 2D occupancy grid in the ROS convention (nav_msgs/OccupancyGrid, map_server).
///
/// Cell (cx, cy) covers world x in origin.x + [cx, cx + 1) * resolution and likewise y, for a
/// grid that is not rotated (origin yaw 0); with a yaw the grid is rotated about its origin.
/// Row cy = 0 is the one at the origin (the bottom row of the map image). Values: -1 unknown,
/// 0..100 occupancy in percent.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace percept {

class OccupancyGrid {
public:
    static constexpr std::int8_t kUnknown = -1;

    OccupancyGrid() = default;
    /// All cells unknown. Preconditions: width, height > 0; resolution_m > 0 and finite.
    OccupancyGrid(int width, int height, double resolution_m, const Eigen::Vector3d& origin);

    int width() const { return width_; }
    int height() const { return height_; }
    double resolution_m() const { return resolution_m_; }
    /// x (m), y (m), yaw (rad) of cell (0, 0)'s outer corner in the world.
    const Eigen::Vector3d& origin() const { return origin_; }
    bool empty() const { return cells_.empty(); }

    std::int8_t& at(int cx, int cy) { return cells_[static_cast<std::size_t>(cy) * width_ + cx]; }
    std::int8_t at(int cx, int cy) const {
        return cells_[static_cast<std::size_t>(cy) * width_ + cx];
    }
    const std::vector<std::int8_t>& cells() const { return cells_; }

    /// The cell holding a world point (x, y), or nullopt outside the grid.
    std::optional<Eigen::Vector2i> WorldToCell(const Eigen::Vector2d& p_world) const;
    /// The world position of a cell's centre.
    Eigen::Vector2d CellCenter(int cx, int cy) const;
    /// Occupancy probability in [0, 1] at a world point; nullopt outside or in unknown cells.
    std::optional<double> OccupancyAt(const Eigen::Vector2d& p_world) const;

private:
    int width_ = 0;
    int height_ = 0;
    double resolution_m_ = 0.0;
    Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
    std::vector<std::int8_t> cells_;
};

}  // namespace percept
