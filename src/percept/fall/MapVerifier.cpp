#include "percept/fall/MapVerifier.hpp"

#include "percept/core/Error.hpp"

#include <cmath>

namespace percept::fall {

std::string_view ToString(MapVerdict v) {
    switch (v) {
        case MapVerdict::kFree: return "free";
        case MapVerdict::kOccupied: return "occupied";
        case MapVerdict::kUnknown: return "unknown";
        case MapVerdict::kOutside: return "outside the map";
    }
    return "?";
}

MapVerifier::MapVerifier(OccupancyGrid map, MapVerifierConfig config) : map_(std::move(map)), config_(config) {
    PERCEPT_ENSURE(!map_.empty(), "map verification needs a map; this one has no cells");
    PERCEPT_ENSURE(config_.occupied_threshold > 0 && config_.occupied_threshold <= 1,
                   "map verification: occupied_threshold must be in (0, 1], not {}", config_.occupied_threshold);
    PERCEPT_ENSURE(config_.expected_resolution_m <= 0 ||
                       std::abs(map_.resolution_m() - config_.expected_resolution_m) < 1e-6,
                   "map verification: the map has {} m per cell, the robot's map {} m: wrong map file?",
                   map_.resolution_m(), config_.expected_resolution_m);
}

MapVerdict MapVerifier::Check(const Eigen::Vector3d& p) const {
    if (!p.allFinite()) return MapVerdict::kOutside;
    const auto cell = map_.WorldToCell(p.head<2>());
    if (!cell) return MapVerdict::kOutside;
    const std::int8_t v = map_.at(cell->x(), cell->y());
    if (v < 0) return MapVerdict::kUnknown;
    return v / 100.0 >= config_.occupied_threshold ? MapVerdict::kOccupied : MapVerdict::kFree;
}

}  // namespace percept::fall
