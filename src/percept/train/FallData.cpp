#include "percept/train/FallData.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/core/Error.hpp"
#include "percept/core/Random.hpp"
#include "percept/sim/Simulator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

namespace percept::train {
namespace {

using Eigen::Vector2d;

struct Piece {
    std::string type;
    Vector2d xy;
    Eigen::Vector3d size;
    double yaw_deg = 0;
};

std::string PieceYaml(const Piece& p) {
    return fmt::format("  - {{type: {}, position: [{:.3f}, {:.3f}], size: [{:.3f}, {:.3f}, {:.3f}], yaw_deg: {:.1f}}}\n",
                       p.type, p.xy.x(), p.xy.y(), p.size.x(), p.size.y(), p.size.z(), p.yaw_deg);
}

}  // namespace

std::string ToString(SceneFamily f) {
    switch (f) {
        case SceneFamily::kOpen: return "open";
        case SceneFamily::kCluttered: return "cluttered";
        case SceneFamily::kNegatives: return "negatives";
    }
    return "?";
}

bool ParseSceneFamily(const std::string& s, SceneFamily& out) {
    if (s == "open") out = SceneFamily::kOpen;
    else if (s == "cluttered") out = SceneFamily::kCluttered;
    else if (s == "negatives") out = SceneFamily::kNegatives;
    else return false;
    return true;
}

namespace {

bool Clear(const sim::Scene& scene, const Vector2d& xy, double clearance) {
    for (double c : {0.0, 0.1, 0.2, clearance})
        if (c <= clearance && !scene.IsFree(xy, c)) return false;
    return true;
}

sim::Scenario LyingSceneAttempt(SceneFamily family, std::uint64_t seed, int views, std::uint64_t attempt) {
    const int fam = static_cast<int>(family);
    Rng rng(SubSeed(seed, 11 + 12 * static_cast<std::uint64_t>(fam), attempt));
    const bool open = family == SceneFamily::kOpen, empty = family == SceneFamily::kNegatives;
    const double sx = open ? rng.Uniform(7, 11) : empty ? rng.Uniform(4, 9) : rng.Uniform(4.5, 7);
    const double sy = open ? rng.Uniform(6, 9) : empty ? rng.Uniform(4, 8) : rng.Uniform(4, 6);
    const std::string head = fmt::format("scenario: {}-{}\nseed: {}\nduration_s: 10\nlights: {}\nroom: {{size: [{:.3f}, {:.3f}], height: 2.7}}\n",
                                         ToString(family), seed, seed, rng.Chance(0.5) ? "true" : "false", sx, sy);
    // Furniture along the walls and in the room, then small objects.
    std::vector<Piece> pieces;
    const int big = open ? 3 + static_cast<int>(rng.Uniform(0, 4))
                         : empty ? 5 + static_cast<int>(rng.Uniform(0, 6)) : 4 + static_cast<int>(rng.Uniform(0, 3));
    const char* kinds[] = {"table", "chair", "cabinet", "sofa", "box", "table", "chair"};
    for (int i = 0; i < big; ++i) {
        Piece p;
        p.type = kinds[static_cast<int>(rng.Uniform(0, 7)) % 7];
        if (p.type == "table") p.size = {rng.Uniform(0.8, 1.6), rng.Uniform(0.6, 1.0), rng.Uniform(0.45, 0.8)};
        else if (p.type == "chair") p.size = {0.45, 0.45, 0.9};
        else if (p.type == "cabinet") p.size = {rng.Uniform(0.4, 1.2), rng.Uniform(0.4, 0.6), rng.Uniform(0.8, 1.9)};
        else if (p.type == "sofa") p.size = {0.9, rng.Uniform(1.6, 2.2), 0.85};
        else p.size = {rng.Uniform(0.5, 1.5), rng.Uniform(0.4, 1.0), rng.Uniform(0.3, 0.8)};
        p.xy = {rng.Uniform(0.6, sx - 0.6), rng.Uniform(0.6, sy - 0.6)};
        p.yaw_deg = rng.Chance(0.6) ? 90.0 * static_cast<int>(rng.Uniform(0, 4)) : rng.Uniform(0, 180);
        pieces.push_back(p);
    }
    // Small things on the floor: bags, pets, clothes, a rolled carpet (hard negatives).
    const int small = open ? 2 + static_cast<int>(rng.Uniform(0, 4))
                           : empty ? 10 + static_cast<int>(rng.Uniform(0, 16)) : 6 + static_cast<int>(rng.Uniform(0, 8));
    for (int i = 0; i < small; ++i) {
        Piece p;
        const double k = rng.Uniform();
        if (k < 0.3) p.type = "blob", p.size = {rng.Uniform(0.3, 0.5), rng.Uniform(0.2, 0.3), rng.Uniform(0.25, 0.4)};  // bag
        else if (k < 0.5) p.type = "blob", p.size = {rng.Uniform(0.4, 0.7), rng.Uniform(0.2, 0.3), rng.Uniform(0.2, 0.35)};  // pet
        else if (k < 0.75) p.type = "box", p.size = {rng.Uniform(0.4, 0.9), rng.Uniform(0.3, 0.6), rng.Uniform(0.03, 0.08)};  // clothes
        else if (k < 0.85) p.type = "box", p.size = {rng.Uniform(1.2, 2.0), rng.Uniform(0.2, 0.35), rng.Uniform(0.15, 0.3)};  // carpet roll
        else p.type = "box", p.size = {rng.Uniform(0.2, 0.5), rng.Uniform(0.2, 0.5), rng.Uniform(0.2, 0.5)};  // boxes
        p.xy = {rng.Uniform(0.4, sx - 0.4), rng.Uniform(0.4, sy - 0.4)};
        p.yaw_deg = rng.Uniform(0, 180);
        pieces.push_back(p);
    }
    std::string furniture = "furniture:\n";
    for (const Piece& p : pieces) furniture += PieceYaml(p);
    if (!open && rng.Chance(0.5))
        furniture += fmt::format("  - {{type: glass, position: [{:.3f}, {:.3f}], size: [1.5, 0.02, 1.2], base_z: 0.6}}\n",
                                 sx / 2, sy - 0.05);
    // Drop pieces that overlap by parsing the room alone and re-adding one by one.
    const std::string probe_cam = fmt::format("cameras:\n  - {{id: probe, position: [{:.3f}, {:.3f}, 2.5], look_at: [{:.3f}, {:.3f}, 0.0]}}\n",
                                              sx / 2, sy / 2, sx / 2 + 1, sy / 2);
    std::string kept;
    for (const Piece& p : pieces) {
        const sim::Scenario probe = sim::ParseScenario(head + kept + probe_cam, "lying-scene");
        if (!probe.scene.IsFree(p.xy, 0.5 * std::max(p.size.x(), p.size.y()) + 0.1)) continue;
        if (kept.empty()) kept = "furniture:\n";
        kept += PieceYaml(p);
    }
    if (furniture.find("glass") != std::string::npos && kept.find("glass") == std::string::npos)
        kept += (kept.empty() ? "furniture:\n" : "") + furniture.substr(furniture.find("  - {type: glass"));
    const sim::Scenario room = sim::ParseScenario(head + kept + probe_cam, "lying-scene");
    // People: 1-3 lying (the pelvis rests 0.6 m behind the start), 0-1 standing.
    const char* poses[] = {"back", "front", "side", "curled", "spread"};
    std::string people = "people:\n";
    std::vector<Vector2d> placed;
    const int lying = empty ? 0 : 1 + static_cast<int>(rng.Uniform(0, open ? 3 : 2));
    int id = 1;
    for (int tries = 0; tries < 300 && id <= lying; ++tries) {
        const Vector2d xy(rng.Uniform(0.9, sx - 0.9), rng.Uniform(0.9, sy - 0.9));
        const double heading = rng.Uniform(-M_PI, M_PI);
        const std::string pose = poses[static_cast<int>(rng.Uniform(0, 5)) % 5];
        const Vector2d rest = xy + (pose == "front" ? 0.6 : -0.6) * Vector2d(std::cos(heading), std::sin(heading));
        if (!Clear(room.scene, xy, 0.3) || !Clear(room.scene, rest, 0.45)) continue;
        bool far = true;
        for (const Vector2d& q : placed) far = far && (q - rest).norm() > 2.2;
        if (!far) continue;
        placed.push_back(rest);
        people += fmt::format("  - {{id: {}, height_m: {:.2f}, start: [{:.3f}, {:.3f}], heading_deg: {:.1f}, script: [{{fall: {}}}, {{lie: 100}}]}}\n",
                              id, rng.Uniform(1.5, 1.9), xy.x(), xy.y(), heading * 180 / M_PI, pose);
        ++id;
    }
    if (!empty && rng.Chance(0.4)) {
        for (int tries = 0; tries < 100; ++tries) {
            const Vector2d xy(rng.Uniform(0.8, sx - 0.8), rng.Uniform(0.8, sy - 0.8));
            bool far = Clear(room.scene, xy, 0.4);
            for (const Vector2d& q : placed) far = far && (q - xy).norm() > 1.5;
            if (!far) continue;
            people += fmt::format("  - {{id: {}, height_m: {:.2f}, start: [{:.3f}, {:.3f}], heading_deg: {:.1f}, script: [{{stand: 100}}]}}\n",
                                  id++, rng.Uniform(1.5, 1.9), xy.x(), xy.y(), rng.Uniform(-180, 180));
            break;
        }
    }
    // Robot-like views: the camera 1.1 m above a free floor point 1.5-5 m from a target, looking
    // at the floor 2 m ahead (home-patrol's mount).
    std::string cams = "cameras:\n";
    for (int v = 0, tries = 0; v < views && tries < 500; ++tries) {
        const Vector2d target = !placed.empty() && rng.Chance(0.8)
                                    ? placed[static_cast<std::size_t>(rng.Uniform(0, double(placed.size())))]
                                    : Vector2d(rng.Uniform(0.5, sx - 0.5), rng.Uniform(0.5, sy - 0.5));
        const double dist = rng.Uniform(1.5, 5.0), dir = rng.Uniform(-M_PI, M_PI);
        const Vector2d base = target + dist * Vector2d(std::cos(dir), std::sin(dir));
        if (base.x() < 0.4 || base.y() < 0.4 || base.x() > sx - 0.4 || base.y() > sy - 0.4) continue;
        if (!Clear(room.scene, base, 0.3)) continue;
        const double yaw = std::atan2(target.y() - base.y(), target.x() - base.x()) + rng.Uniform(-0.4, 0.4);
        const Vector2d fwd(std::cos(yaw), std::sin(yaw));
        const Vector2d pos = base + 0.1 * fwd, look = base + 2.0 * fwd;
        cams += fmt::format("  - {{id: v{}, sensor: kinect2, position: [{:.3f}, {:.3f}, 1.1], look_at: [{:.3f}, {:.3f}, 0.1], rate_hz: 15}}\n",
                            v, pos.x(), pos.y(), look.x(), look.y());
        ++v;
    }
    if (people == "people:\n") people.clear();  // nobody in the room
    return sim::ParseScenario(head + kept + cams + people, fmt::format("lying-scene {}-{}", ToString(family), seed));
}

}  // namespace

sim::Scenario LyingScene(SceneFamily family, std::uint64_t seed, int views) {
    PERCEPT_ENSURE(views >= 1 && views <= 16, "a lying scene needs 1..16 views, not {}", views);
    // A random layout can still put a body on a small object that the free-space probe missed,
    // or a camera facing a wall too closely: then the next layout of the same seed.
    std::string last;
    for (std::uint64_t attempt = 0; attempt < 20; ++attempt) {
        try {
            sim::Scenario s = LyingSceneAttempt(family, seed, views, attempt);
            const sim::Simulator check(s, sim::SimOptions{.labels = false});  // every camera sees the room
            return s;
        } catch (const Error& e) {
            last = e.what();
        }
    }
    PERCEPT_THROW("no valid lying scene for {} seed {}: {}", ToString(family), seed, last);
}

std::pair<int, double> MajorityPerson(const FallFrame& f, const std::vector<std::size_t>& points) {
    if (points.empty()) return {-1, 0.0};
    std::map<int, std::size_t> count;
    for (std::size_t i : points) {
        const int p = f.point_person[i];
        if (p >= 0) ++count[p];
    }
    int best = -1;
    std::size_t n = 0;
    for (auto [p, c] : count)
        if (c > n) best = p, n = c;
    return {best, double(n) / double(points.size())};
}

std::vector<FallFrame> MakeFallFrames(SceneFamily family, std::uint64_t first_seed, int count,
                                      const FallDataConfig& config,
                                      const std::function<void(const std::string&)>& progress) {
    std::vector<FallFrame> frames;
    fall::FallDetectorConfig dc = config.detector;
    dc.keep_pixels = true;
    fall::FallDetector detector(dc);
    PointCloud cloud;
    for (int s = 0; s < count; ++s) {
        const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(s);
        sim::Simulator sim(LyingScene(family, seed, config.views));
        const double t = config.render_time_s;
        const GroundTruthFrame truth = sim.TruthAt(t);
        for (std::size_t c = 0; c < sim.network().cameras.size(); ++c) {
            const CameraInfo& cam = sim.network().cameras[c];
            cloud::CloudConfig cc;
            cc.depth_unit_m = cam.depth_unit_m;
            cloud::CloudGenerator gen(*cam.depth, cc);
            const sim::SimFrame sf = sim.Render(c, 0, t);
            gen.Process(sf.frame.depth, nullptr, nullptr, cloud);
            FallFrame f;
            f.scene = sim.scenario().name + "/" + cam.id;
            f.segmented = detector.Segment(cloud, sf.frame.T_world_cam);
            f.T_map_floor = Isometry3d::Identity();  // fixed cameras: the floor frame is the world
            // Which scenario person each label marks, and whether they lie.
            const auto& spec = sim.scenario().people;
            std::vector<int> lying_index(spec.size(), -1);
            for (std::size_t p = 0; p < spec.size(); ++p)
                for (const PersonTruth& pt : truth.people)
                    if (pt.id == spec[p].id && pt.fallen) {
                        LyingTruth lt;
                        lt.id = pt.id;
                        // Where the person lies: the pelvis on the floor (the scenario's rest point).
                        lt.position = pt.position;
                        lying_index[p] = static_cast<int>(f.lying.size());
                        f.lying.push_back(lt);
                    }
            const auto& ids = sf.truth.person_ids;
            f.point_person.assign(f.segmented.points.size(), -1);
            for (std::size_t k = 0; k < f.segmented.pixels.size(); ++k) {
                const int px = f.segmented.pixels[k];
                const int mark = ids.empty() ? 0 : ids.data()[px];
                if (mark > 0 && static_cast<std::size_t>(mark) <= spec.size()) {
                    f.point_person[k] = lying_index[static_cast<std::size_t>(mark - 1)];
                    if (f.point_person[k] >= 0) ++f.lying[static_cast<std::size_t>(f.point_person[k])].points;
                }
            }
            f.patch_label.resize(f.segmented.patches.size());
            for (std::size_t i = 0; i < f.segmented.patches.size(); ++i) {
                const fall::Patch& p = f.segmented.patches[i];
                std::size_t own = 0;
                for (std::size_t k = p.begin; k < p.end; ++k) own += f.point_person[k] >= 0;
                const double frac = p.size() ? double(own) / double(p.size()) : 0.0;
                f.patch_label[i] = frac >= 0.5 ? 1 : frac <= 0.1 ? 0 : -1;
            }
            // People with too few points are not "seen" in this view.
            std::vector<LyingTruth> seen;
            const std::size_t stride2 = static_cast<std::size_t>(config.detector.stride * config.detector.stride);
            std::vector<int> remap(f.lying.size(), -1);
            for (std::size_t p = 0; p < f.lying.size(); ++p)
                if (f.lying[p].points * stride2 >= config.min_pixels) remap[p] = static_cast<int>(seen.size()), seen.push_back(f.lying[p]);
                else f.lying_unseen.push_back(f.lying[p].position);
            for (int& pp : f.point_person)
                if (pp >= 0) pp = remap[static_cast<std::size_t>(pp)];
            f.lying = std::move(seen);
            frames.push_back(std::move(f));
        }
        if (progress) progress(fmt::format("{} scene {} ({} of {}): {} frames", ToString(family), seed, s + 1, count, frames.size()));
    }
    return frames;
}

}  // namespace percept::train
