#pragma once
/// Map verification (seed thesis Sec. 6.2.2, Eq. 6.1): a detection, projected through the
/// robot's pose into the static occupancy map, is rejected where the map is unknown or where
/// the occupancy is at least `occupied_threshold` (K = 0.30): people do not lie inside walls or
/// large furniture, and glass and mirror artefacts fall outside the free space.
#include "percept/core/OccupancyGrid.hpp"
#include "percept/core/Transform.hpp"

#include <Eigen/Core>

#include <string_view>

namespace percept::fall {

enum class MapVerdict {
    kFree,      ///< accepted
    kOccupied,  ///< occupancy >= threshold
    kUnknown,   ///< an unknown cell
    kOutside,   ///< outside the map
};
std::string_view ToString(MapVerdict v);

struct MapVerifierConfig {
    double occupied_threshold = 0.30;  ///< K (Sec. 6.2.2)
    /// The resolution the map must have (m/cell), e.g. the robot's map server's; 0: any.
    double expected_resolution_m = 0;
};

class MapVerifier {
public:
    /// Throws percept::Error for an empty map, a threshold outside (0, 1], or a resolution other
    /// than expected_resolution_m.
    explicit MapVerifier(OccupancyGrid map, MapVerifierConfig config = {});
    /// `p_map`: the detection in the map frame (x, y; z ignored).
    MapVerdict Check(const Eigen::Vector3d& p_map) const;
    /// A detection in the robot's floor frame, through the robot pose T_map_base.
    MapVerdict Check(const Isometry3d& T_map_base, const Eigen::Vector3d& p_base) const {
        return Check(T_map_base * p_base);
    }
    const OccupancyGrid& map() const { return map_; }

private:
    OccupancyGrid map_;
    MapVerifierConfig config_;
};

}  // namespace percept::fall
