#include "percept/view/ViewState.hpp"

#include "percept/core/JointModel.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace percept::view {
namespace {

using nlohmann::json;

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json Vec3(const Eigen::Vector3d& v) { return {Num(v.x()), Num(v.y()), Num(v.z())}; }

json CameraJson(const CameraInfo& c) {
    // The frustum of the imager that sees the scene: depth, else color.
    const Intrinsics* k = c.depth ? &*c.depth : c.color ? &*c.color : nullptr;
    Isometry3d T = c.T_world_cam;
    if (!c.depth && c.color) T = c.T_world_cam * c.T_cam_color;
    const Eigen::Matrix3d R = T.rotation();
    json j = {{"id", c.id},
              {"sensor", c.sensor},
              {"rate_hz", c.rate_hz},
              {"depth", c.has_depth},
              {"mount", c.mount == Mount::kRobot ? "robot" : "fixed"},
              {"position", Vec3(T.translation())},
              // R (camera to world) by rows: a camera-frame point p is at position + R p.
              {"rotation", {Vec3(R.row(0)), Vec3(R.row(1)), Vec3(R.row(2))}}};
    if (k) j["intrinsics"] = {{"width", k->width()}, {"height", k->height()}, {"fx", k->fx()},
                              {"fy", k->fy()},       {"cx", k->cx()},         {"cy", k->cy()}};
    return j;
}

}  // namespace

MapCells EncodeMap(const OccupancyGrid& map) {
    constexpr int kMaxSide = 1024;
    const int k = std::max(1, (std::max(map.width(), map.height()) + kMaxSide - 1) / kMaxSide);
    MapCells m;
    m.width = (map.width() + k - 1) / k;
    m.height = (map.height() + k - 1) / k;
    m.resolution_m = map.resolution_m() * k;
    m.cells.reserve(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height));
    for (int by = 0; by < m.height; ++by)
        for (int bx = 0; bx < m.width; ++bx) {
            int most = OccupancyGrid::kUnknown;
            for (int y = by * k; y < std::min(map.height(), (by + 1) * k); ++y)
                for (int x = bx * k; x < std::min(map.width(), (bx + 1) * k); ++x) most = std::max<int>(most, map.at(x, y));
            m.cells.push_back(most < 0 ? '?' : most >= 50 ? '#' : '.');
        }
    return m;
}

std::string SceneJson(const SceneInfo& scene) {
    json j = {{"type", "scene"}, {"title", scene.title}, {"replay", scene.replay}, {"duration_s", Num(scene.duration_s)},
              {"images", false}, {"cameras", json::array()}, {"joints", json::array()}, {"bones", json::array()}};
    for (const auto& c : scene.network.cameras) j["cameras"].push_back(CameraJson(c));
    for (int i = 0; i < kNumJoints; ++i) j["joints"].push_back(std::string(JointName(static_cast<Joint>(i))));
    for (const auto& [a, b] : Bones()) j["bones"].push_back({Index(a), Index(b)});
    if (scene.map && !scene.map->empty()) {
        const MapCells m = EncodeMap(*scene.map);
        const auto& o = scene.map->origin();
        j["map"] = {{"width", m.width}, {"height", m.height}, {"resolution", m.resolution_m},
                    {"origin", {o.x(), o.y(), o.z()}}, {"cells", m.cells}};
    }
    return j.dump();
}

std::string StateJson(Stamp stamp_ns, double t_s, const std::vector<Track>& tracks, const std::vector<Track>& people,
                      const std::vector<NodeRow>& nodes, bool playing) {
    json j = {{"type", "state"}, {"stamp_ns", stamp_ns}, {"t", Num(t_s)}, {"playing", playing},
              {"tracks", json::array()}, {"people", json::array()}, {"nodes", json::array()}};
    for (const Track& t : tracks) {
        json jt = {{"id", t.id}, {"stable_id", t.stable_id}, {"name", t.name}, {"position", Vec3(t.position)},
                   {"velocity", Vec3(t.velocity)}, {"fallen", t.fallen}, {"confidence", Num(t.confidence)}};
        json joints = json::array();
        for (int i = 0; i < kNumJoints; ++i) {
            const bool valid = t.skeleton && t.skeleton->joints[i].valid && t.skeleton->joints[i].position.allFinite();
            joints.push_back(valid ? Vec3(t.skeleton->joints[i].position) : json(nullptr));
        }
        jt["joints"] = std::move(joints);
        j["tracks"].push_back(std::move(jt));
    }
    for (const Track& p : people)
        j["people"].push_back({{"id", p.id}, {"x", Num(p.position.x())}, {"y", Num(p.position.y())},
                               {"height", Num(p.height_m)}, {"confidence", Num(p.confidence)}});
    for (const NodeRow& n : nodes)
        j["nodes"].push_back({{"name", n.name}, {"cameras", n.cameras}, {"rate_hz", Num(n.rate_hz)}, {"frames", n.frames},
                              {"dropped", n.dropped}, {"latency_ms", Num(n.latency_ms)},
                              {"clock_offset_ms", n.clock_valid ? Num(n.clock_offset_ms) : json(nullptr)},
                              {"clock_sigma_ms", n.clock_valid ? Num(n.clock_sigma_ms) : json(nullptr)},
                              {"stale", n.stale}, {"message", n.message}});
    return j.dump();
}

}  // namespace percept::view
