#include "percept/core/OccupancyGrid.hpp"

#include "percept/core/Error.hpp"

#include <cmath>

namespace percept {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m,
                             const Eigen::Vector3d& origin)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_(origin) {
    PERCEPT_ENSURE(width > 0 && height > 0, "occupancy grid size must be positive, got {}x{}",
                   width, height);
    PERCEPT_ENSURE(std::isfinite(resolution_m) && resolution_m > 0,
                   "occupancy grid resolution must be > 0, got {}", resolution_m);
    PERCEPT_ENSURE(origin.allFinite(), "occupancy grid origin must be finite");
    cells_.assign(static_cast<std::size_t>(width) * height, kUnknown);
}

std::optional<Eigen::Vector2i> OccupancyGrid::WorldToCell(const Eigen::Vector2d& p) const {
    if (empty() || !p.allFinite()) return std::nullopt;
    const double c = std::cos(origin_.z()), s = std::sin(origin_.z());
    const double dx = p.x() - origin_.x(), dy = p.y() - origin_.y();
    // Rotate into the grid frame (inverse of the origin's yaw).
    const double gx = c * dx + s * dy, gy = -s * dx + c * dy;
    const double fx = std::floor(gx / resolution_m_), fy = std::floor(gy / resolution_m_);
    if (fx < 0 || fy < 0 || fx >= width_ || fy >= height_) return std::nullopt;
    return Eigen::Vector2i(static_cast<int>(fx), static_cast<int>(fy));
}

Eigen::Vector2d OccupancyGrid::CellCenter(int cx, int cy) const {
    const double gx = (cx + 0.5) * resolution_m_, gy = (cy + 0.5) * resolution_m_;
    const double c = std::cos(origin_.z()), s = std::sin(origin_.z());
    return {origin_.x() + c * gx - s * gy, origin_.y() + s * gx + c * gy};
}

std::optional<double> OccupancyGrid::OccupancyAt(const Eigen::Vector2d& p) const {
    const auto cell = WorldToCell(p);
    if (!cell) return std::nullopt;
    const std::int8_t v = at(cell->x(), cell->y());
    if (v < 0) return std::nullopt;
    return v / 100.0;
}

}  // namespace percept
