#pragma once
/// What the live viewer (web/, docs/viewer.md) is sent: one "scene" message when a page
/// connects (cameras with their poses and fields of view, the skeleton's joints and bones, live
/// or replay) and a "state" message per output of the master (tracks with their skeletons,
/// people, node status). Both are JSON text; the format is documented in docs/viewer.md.

#include "percept/core/Camera.hpp"
#include "percept/core/OccupancyGrid.hpp"
#include "percept/core/Time.hpp"
#include "percept/core/Track.hpp"

#include <optional>
#include <string>
#include <vector>

namespace percept::view {

/// One row of the viewer's node table: a camera node as the master sees it.
struct NodeRow {
    std::string name;
    std::vector<std::string> cameras;
    double rate_hz = 0;          ///< outputs per second, recently
    std::uint64_t frames = 0, dropped = 0;
    double latency_ms = 0;       ///< the node's own capture-to-publication latency
    bool clock_valid = false;    ///< the master has estimated this node's clock
    double clock_offset_ms = 0, clock_sigma_ms = 0;
    bool stale = false;          ///< no heartbeat (or output) for the stale time
    std::string message;         ///< the node's last status message ("done", a warning, ...)
};

/// What the page needs to know once.
struct SceneInfo {
    NetworkInfo network;
    bool replay = false;      ///< a finished run played back (play, pause and seek work)
    double duration_s = 0;    ///< with replay: its length
    std::string title;        ///< shown in the page's header
    /// The occupancy map drawn on the floor (--map), when there is one.
    std::optional<OccupancyGrid> map;
};

/// The map as the scene message carries it: at most 1024 cells a side (a larger map is
/// reduced, each cell the most occupied of its block), one character per cell, rows from the
/// origin's: '#' occupied (>= 50 %), '.' free, '?' unknown.
struct MapCells {
    int width = 0, height = 0;
    double resolution_m = 0;
    std::string cells;
};
MapCells EncodeMap(const OccupancyGrid& map);

/// The "scene" message.
std::string SceneJson(const SceneInfo& scene);

/// The "state" message at `stamp_ns` (t_s: seconds since the run's first output). Non-finite
/// numbers are written as null, so that the page never reads NaN.
std::string StateJson(Stamp stamp_ns, double t_s, const std::vector<Track>& tracks, const std::vector<Track>& people,
                      const std::vector<NodeRow>& nodes, bool playing = true);

}  // namespace percept::view
