// Scenario files (docs/simulation.md).
#include "percept/core/Error.hpp"
#include "percept/io/internal/Yaml.hpp"
#include "percept/core/Random.hpp"
#include "percept/sim/Scenario.hpp"

#include <cmath>
#include <limits>
#include <fstream>
#include <sstream>

namespace percept::sim {

namespace {

using io::internal::YamlMap;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Vector3f Color(const YamlMap& m, const std::string& key, const Eigen::Vector3f& fallback) {
    if (!m.Has(key)) return fallback;
    const auto v = m.GetDoubles(key, 3);
    for (double c : v) {
        if (c < 0 || c > 255) m.Fail(key, "color components must be in 0..255");
    }
    return Eigen::Vector3f(static_cast<float>(v[0]), static_cast<float>(v[1]),
                           static_cast<float>(v[2])) / 255.0f;
}

Vector2d Xy(const YamlMap& m, const std::string& key) {
    const auto v = m.GetDoubles(key, 2);
    return {v[0], v[1]};
}

Vector3d Xyz(const YamlMap& m, const std::string& key) {
    const auto v = m.GetDoubles(key, 3);
    return {v[0], v[1], v[2]};
}

// A list of [x, y] points.
std::vector<Vector2d> Points(const YamlMap& m, const std::string& key) {
    const YAML::Node n = m.node()[key];
    if (!n || !n.IsSequence() || n.size() == 0) m.Fail(key, "expected a list of [x, y] points");
    std::vector<Vector2d> out;
    for (const auto& p : n) {
        if (!p.IsSequence() || p.size() != 2) m.Fail(key, "expected a list of [x, y] points");
        try {
            out.emplace_back(p[0].as<double>(), p[1].as<double>());
        } catch (const YAML::Exception&) {
            m.Fail(key, "expected a list of [x, y] points");
        }
    }
    return out;
}

void CheckFree(const Scene& scene, const YamlMap& m, const std::string& key, const Vector2d& p,
               const std::string& what) {
    if (p.x() < 0 || p.y() < 0 || p.x() > scene.size_x() || p.y() > scene.size_y()) {
        m.Fail(key, fmt::format("{} ({}, {}) is outside the room (0..{} x 0..{})", what, p.x(),
                                p.y(), scene.size_x(), scene.size_y()));
    }
    if (!scene.IsFree(p, 0.15)) {
        m.Fail(key, fmt::format("{} ({}, {}) is inside furniture or a wall", what, p.x(), p.y()));
    }
}

Material MaterialOf(const YamlMap& m, const Eigen::Vector3f& color, float ir) {
    Material mat;
    mat.albedo = Color(m, "color", color);
    mat.ir_albedo = static_cast<float>(m.GetDouble("ir_albedo", ir));
    if (mat.ir_albedo < 0 || mat.ir_albedo > 1) m.Fail("ir_albedo", "must be in 0..1");
    return mat;
}

void ReadFurniture(const YamlMap& f, Scene& scene) {
    f.AllowOnly({"type", "position", "size", "yaw_deg", "color", "ir_albedo", "base_z"});
    const std::string type = f.GetString("type");
    const Vector2d xy = Xy(f, "position");
    const Vector3d size = Xyz(f, "size");
    if ((size.array() <= 0).any()) f.Fail("size", "sizes must be positive");
    const double yaw = f.GetDouble("yaw_deg", 0) * kDeg;
    const Eigen::Vector3f brown(0.45f, 0.32f, 0.2f);
    if (type == "table") scene.AddTable(xy, size, yaw, MaterialOf(f, brown, 0.45f));
    else if (type == "chair") scene.AddChair(xy, size, yaw, MaterialOf(f, brown, 0.45f));
    else if (type == "sofa") scene.AddSofa(xy, size, yaw, MaterialOf(f, {0.3f, 0.3f, 0.45f}, 0.3f));
    else if (type == "box" || type == "wall" || type == "cabinet" || type == "shelf")
        scene.AddBox(type, xy, size, yaw, MaterialOf(f, {0.7f, 0.7f, 0.68f}, 0.55f), f.GetDouble("base_z", 0));
    else if (type == "blob") scene.AddBlob("blob", xy, size, yaw, MaterialOf(f, {0.5f, 0.4f, 0.3f}, 0.4f));
    else if (type == "glass") {
        Material glass = MaterialOf(f, {0.8f, 0.85f, 0.9f}, 0.1f);
        glass.glass = true;
        scene.AddBox("glass", xy, size, yaw, glass, f.GetDouble("base_z", 0));
    } else {
        f.Fail("type", fmt::format("unknown furniture '{}' (table, chair, sofa, box, wall, cabinet, "
                                   "shelf, blob, glass)", type));
    }
}

// Distance from p to segment a-b.
double SegmentDistance(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
    const Vector2d ab = b - a;
    const double s = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (a + s * ab)).norm();
}

// Random small objects on free floor, away from `keep_clear` paths (pairs of points).
void AddClutter(const YamlMap& c, std::uint64_t seed, Scene& scene,
                const std::vector<std::pair<Vector2d, Vector2d>>& keep_clear) {
    c.AllowOnly({"count", "seed", "max_size"});
    const long long count = c.GetInt("count");
    if (count < 0 || count > 500) c.Fail("count", "must be in 0..500");
    const double max_size = c.GetDouble("max_size", 0.45);
    Rng rng(SubSeed(seed, 77, static_cast<std::uint64_t>(c.GetInt("seed", 0))));
    for (long long i = 0, tries = 0; i < count && tries < 100 * (count + 1); ++tries) {
        const Vector2d xy(rng.Uniform(0.3, scene.size_x() - 0.3), rng.Uniform(0.3, scene.size_y() - 0.3));
        if (!scene.IsFree(xy, max_size)) continue;
        bool clear = true;
        for (const auto& [a, b] : keep_clear) clear = clear && SegmentDistance(xy, a, b) > 0.9;
        if (!clear) continue;
        const Vector3d size(rng.Uniform(0.1, max_size), rng.Uniform(0.1, max_size),
                            rng.Uniform(0.05, max_size));
        Material m;
        m.albedo = Eigen::Vector3f(static_cast<float>(rng.Uniform(0.1, 0.9)),
                                   static_cast<float>(rng.Uniform(0.1, 0.9)),
                                   static_cast<float>(rng.Uniform(0.1, 0.9)));
        m.ir_albedo = static_cast<float>(rng.Uniform(0.15, 0.7));
        if (rng.Chance(0.5)) scene.AddBox("clutter", xy, size, rng.Uniform(0, 3.14), m);
        else scene.AddBlob("clutter", xy, size, rng.Uniform(0, 3.14), m);
        ++i;
    }
}

CameraSpec ReadCamera(const YamlMap& c, const Scenario& s) {
    c.AllowOnly({"id", "sensor", "position", "look_at", "mount", "rate_hz", "jitter_ms",
                 "drop_rate", "clock_offset_ms", "streams", "color_size", "noise_scale"});
    CameraSpec cam;
    cam.where = c.Where();
    cam.id = c.GetString("id");
    const std::string sensor = c.GetString("sensor", "kinect2");
    const auto model = SensorModel::ByName(sensor);
    if (!model) c.Fail("sensor", fmt::format("unknown sensor '{}' (kinect2, kinect1, realsense)", sensor));
    cam.sensor = *model;
    cam.sensor.noise_scale = c.GetDouble("noise_scale", 1.0);
    if (cam.sensor.noise_scale < 0) c.Fail("noise_scale", "must be >= 0");
    const std::string mount = c.GetString("mount", "fixed");
    if (mount == "robot") cam.mount = Mount::kRobot;
    else if (mount != "fixed") c.Fail("mount", fmt::format("must be fixed or robot, got '{}'", mount));
    cam.position = Xyz(c, "position");
    cam.look_at = Xyz(c, "look_at");
    if ((cam.look_at - cam.position).norm() < 0.1) c.Fail("look_at", "must differ from position");
    const Vector3d dir = (cam.look_at - cam.position).normalized();
    if (std::abs(dir.z()) > 0.995) c.Fail("look_at", "the camera looks straight up or down; tilt it");
    if (cam.mount == Mount::kFixed) {
        const Vector3d& p = cam.position;
        if (p.x() < 0 || p.y() < 0 || p.x() > s.scene.size_x() || p.y() > s.scene.size_y() ||
            p.z() <= 0 || p.z() >= s.scene.height()) {
            c.Fail("position", fmt::format("the camera ({}, {}, {}) is outside the room", p.x(), p.y(), p.z()));
        }
    }
    cam.rate_hz = c.GetDouble("rate_hz", cam.sensor.rate_hz);
    if (!(cam.rate_hz > 0 && cam.rate_hz <= 120)) c.Fail("rate_hz", "must be in (0, 120]");
    cam.jitter_ms = c.GetDouble("jitter_ms", 1.0);
    if (cam.jitter_ms < 0 || cam.jitter_ms > 0.2 * 1000 / cam.rate_hz) {
        c.Fail("jitter_ms", "must be between 0 and a fifth of the frame period");
    }
    cam.drop_rate = c.GetDouble("drop_rate", 0.0);
    if (cam.drop_rate < 0 || cam.drop_rate >= 1) c.Fail("drop_rate", "must be in [0, 1)");
    cam.clock_offset_ms = c.GetDouble("clock_offset_ms", 0.0);
    if (c.Has("streams")) {
        cam.color = cam.ir = false;
        bool depth = false;
        for (const std::string& st : c.GetStrings("streams")) {
            if (st == "depth") depth = true;
            else if (st == "color") cam.color = true;
            else if (st == "ir") cam.ir = true;
            else c.Fail("streams", fmt::format("unknown stream '{}' (depth, color, ir)", st));
        }
        if (!depth) c.Fail("streams", "a simulated camera always has depth");
    }
    if (!s.lights) cam.color = false;
    if (c.Has("color_size")) {
        const auto v = c.GetDoubles("color_size", 2);
        cam.color_width = static_cast<int>(v[0]);
        cam.color_height = static_cast<int>(v[1]);
        if (cam.color_width < 16 || cam.color_height < 16 || cam.color_width > 4096 || cam.color_height > 4096) {
            c.Fail("color_size", "must be between 16 and 4096 pixels");
        }
    }
    return cam;
}

Action ReadAction(const YamlMap& a, std::size_t index) {
    Action act;
    const std::vector<std::pair<const char*, Action::Kind>> kinds = {
        {"walk", Action::Kind::kWalk}, {"stand", Action::Kind::kStand}, {"gesture", Action::Kind::kGesture},
        {"sit", Action::Kind::kSit},   {"bend", Action::Kind::kBend},   {"fall", Action::Kind::kFall},
        {"lie", Action::Kind::kLie},   {"leave", Action::Kind::kLeave}};
    int found = 0;
    for (const auto& [name, kind] : kinds) {
        if (!a.Has(name)) continue;
        ++found;
        act.kind = kind;
        if (kind == Action::Kind::kWalk) {
            act.waypoints = Points(a, name);
        } else if (kind == Action::Kind::kFall) {
            if (!ParseLyingPose(a.GetString(name), act.lying)) {
                a.Fail(name, fmt::format("unknown lying pose '{}' (back, front, side, curled, spread)",
                                         a.GetString(name)));
            }
        } else {
            act.duration_s = a.GetDouble(name);
            if (!(act.duration_s > 0)) a.Fail(name, "the duration must be > 0 seconds");
        }
    }
    if (found != 1) {
        a.Fail({}, fmt::format("step {} must have exactly one of walk, stand, gesture, sit, bend, "
                               "fall, lie, leave", index + 1));
    }
    a.AllowOnly({"walk", "stand", "gesture", "sit", "bend", "fall", "lie", "leave", "speed_mps"});
    if (act.kind == Action::Kind::kWalk) {
        const YAML::Node sp = a.node()["speed_mps"];
        if (sp && sp.IsSequence()) act.speeds_mps = a.GetDoubles("speed_mps");
        else act.speeds_mps = {a.GetDouble("speed_mps", 1.2)};
    } else if (a.Has("speed_mps")) {
        a.Fail("speed_mps", "only a walk has a speed");
    }
    return act;
}

const Eigen::Vector3f kSkins[] = {{0.93f, 0.76f, 0.64f}, {0.80f, 0.60f, 0.45f}, {0.55f, 0.38f, 0.26f},
                                  {0.36f, 0.24f, 0.17f}, {0.98f, 0.84f, 0.74f}};
const Eigen::Vector3f kHairs[] = {{0.1f, 0.07f, 0.05f}, {0.35f, 0.22f, 0.12f}, {0.8f, 0.65f, 0.4f},
                                  {0.5f, 0.5f, 0.5f}, {0.05f, 0.05f, 0.05f}};

PersonSpec RandomLook(std::uint64_t seed, std::int64_t id) {
    Rng rng(seed);
    PersonSpec p;
    p.id = id;
    p.name = fmt::format("person{}", id);
    p.shape = BodyShape::Random(Mix(seed));
    p.skin = kSkins[rng.Next() % 5];
    p.hair = kHairs[rng.Next() % 5];
    auto color = [&rng] {
        return Eigen::Vector3f(static_cast<float>(rng.Uniform(0.05, 0.95)),
                               static_cast<float>(rng.Uniform(0.05, 0.95)),
                               static_cast<float>(rng.Uniform(0.05, 0.95)));
    };
    p.shirt = color();
    p.trousers = color() * 0.6f;
    p.shoes = Eigen::Vector3f(0.12f, 0.1f, 0.1f);
    p.face_id = static_cast<int>(id);
    return p;
}

bool SegmentFree(const Scene& scene, const Vector2d& a, const Vector2d& b) {
    const int steps = static_cast<int>((b - a).norm() / 0.2) + 1;
    for (int i = 0; i <= steps; ++i) {
        if (!scene.IsFree(a + (b - a) * (static_cast<double>(i) / steps), 0.3)) return false;
    }
    return true;
}

// Closest approach (m) of `mine` to any of `others` over [t0, t1] (present people only).
double Clearance(const Motion& mine, const std::vector<Motion>& others, double t0, double t1) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d a, b;
    for (double t = t0; t <= t1 + 1e-9; t += 0.1) {
        if (!mine.PositionAt(t, a)) continue;
        for (const Motion& o : others)
            if (o.PositionAt(t, b)) best = std::min(best, (a - b).norm());
    }
    return best;
}

// A random walk with pauses, long enough for the whole scenario, that keeps kClearanceM from
// the people already in the scenario (`others`): a walker never walks through another; it
// picks another goal, or waits.
Script RandomScript(const Scene& scene, std::uint64_t seed, double duration, const std::vector<Motion>& others) {
    constexpr double kClearanceM = 0.7;
    Rng rng(seed);
    auto free_point = [&] {
        for (int k = 0; k < 1000; ++k) {
            const Vector2d p(rng.Uniform(0.4, scene.size_x() - 0.4), rng.Uniform(0.4, scene.size_y() - 0.4));
            if (scene.IsFree(p, 0.35)) return p;
        }
        PERCEPT_THROW("the room has no free floor for a random walker");
    };
    Script s;
    for (int k = 0; k < 200; ++k) {  // a start away from everyone at t = 0
        s.start = free_point();
        bool clear = true;
        for (const Motion& o : others) {
            const PersonState b = o.At(0);
            if (b.present && (b.position - s.start).norm() < 1.0) clear = false;
        }
        if (clear) break;
    }
    s.heading_rad = rng.Uniform(-3.14, 3.14);
    double t = 0;
    Vector2d at = s.start;
    Motion motion(s);  // grown one action at a time
    // Appends `a` when it keeps clear of the others; returns whether it did.
    auto try_add = [&](const Action& a, bool force) {
        motion.Append(a);
        if (!force && Clearance(motion, others, t, motion.EndTime()) < kClearanceM) {
            motion.PopBack();
            return false;
        }
        t = motion.EndTime();
        return true;
    };
    auto try_walk = [&](const Vector2d& goal, double speed) {
        Action a;
        a.kind = Action::Kind::kWalk;
        a.waypoints = {goal};
        a.speeds_mps = {speed};
        if (!try_add(a, false)) return false;
        at = goal;
        return true;
    };
    while (t < duration + 1) {
        const double u = rng.Uniform();
        if (u < 0.2) {
            Action a;
            a.kind = u < 0.06 ? Action::Kind::kGesture : Action::Kind::kStand;
            a.duration_s = rng.Uniform(1.0, 4.0);
            if (try_add(a, false)) continue;
        }
        bool moved = false;
        for (int k = 0; k < 30 && !moved; ++k) {
            const Vector2d c = free_point();
            if ((c - at).norm() <= 1.0 || !SegmentFree(scene, at, c)) continue;
            moved = try_walk(c, rng.Uniform(0.8, 1.5));
        }
        if (moved) continue;
        Action wait;
        wait.kind = Action::Kind::kStand;
        wait.duration_s = 1.0;
        if (try_add(wait, false)) continue;
        // Someone is coming this way: step aside, anywhere close that stays clear.
        for (int k = 0; k < 40 && !moved; ++k) {
            const Vector2d c = at + Vector2d(rng.Uniform(-2.0, 2.0), rng.Uniform(-2.0, 2.0));
            if ((c - at).norm() < 0.3 || !scene.IsFree(c, 0.35) || !SegmentFree(scene, at, c)) continue;
            moved = try_walk(c, 1.3);
        }
        if (moved) continue;
        // Boxed in, or every way crosses someone: wait (even if someone then comes close).
        Action a;
        a.kind = Action::Kind::kStand;
        a.duration_s = 1.0;
        try_add(a, true);
    }
    return motion.script();
}

void ReadPeople(const YamlMap& root, Scenario& s) {
    std::int64_t next_id = 1;
    for (const YamlMap& p : root.GetMaps("people")) {
        if (p.Has("random")) {
            p.AllowOnly({"random"});
            const long long n = p.GetInt("random");
            if (n < 0 || n > 100) p.Fail("random", "must be in 0..100");
            // Planning keeps each walker clear of everyone before it: its cost grows with
            // people² x duration (20 walkers for an hour: ~10 s on one core). Beyond this bound
            // the file is refused rather than parsed for hours.
            constexpr double kMaxPlanning = 2e6;  // people² x seconds
            const double people = static_cast<double>(s.people.size()) + static_cast<double>(n);
            if (people * people * s.duration_s > kMaxPlanning)
                p.Fail("random", fmt::format("{:.0f} people for {:.0f} s is more than the random-walk planner takes "
                                             "(people² x duration_s at most {:.0e}, e.g. 20 people for 5000 s, "
                                             "100 for 200 s)",
                                             people, s.duration_s, kMaxPlanning));
            for (long long i = 0; i < n; ++i) {
                const std::uint64_t seed = SubSeed(s.seed, 1000, static_cast<std::uint64_t>(next_id));
                PersonSpec person = RandomLook(seed, next_id++);
                std::vector<Motion> others;
                for (const PersonSpec& o : s.people) others.emplace_back(o.script);
                person.script = RandomScript(s.scene, Mix(seed + 1), s.duration_s, others);
                s.people.push_back(std::move(person));
            }
            continue;
        }
        p.AllowOnly({"id", "name", "height_m", "girth", "skin", "hair", "shirt", "trousers", "shoes",
                     "face_id", "start", "heading_deg", "script"});
        const std::int64_t id = p.GetInt("id", next_id);
        for (const PersonSpec& other : s.people) {
            if (other.id == id) p.Fail("id", fmt::format("person id {} appears twice", id));
        }
        next_id = std::max(next_id, id + 1);
        PersonSpec person = RandomLook(SubSeed(s.seed, 1000, static_cast<std::uint64_t>(id)), id);
        person.name = p.GetString("name", person.name);
        person.shape.height_m = p.GetDouble("height_m", person.shape.height_m);
        if (person.shape.height_m < 1.2 || person.shape.height_m > 2.3) {
            p.Fail("height_m", fmt::format("{} m is not a plausible human height (1.2..2.3)", person.shape.height_m));
        }
        person.shape.girth = p.GetDouble("girth", person.shape.girth);
        if (person.shape.girth < 0.6 || person.shape.girth > 1.8) p.Fail("girth", "must be in 0.6..1.8");
        person.skin = Color(p, "skin", person.skin);
        person.hair = Color(p, "hair", person.hair);
        person.shirt = Color(p, "shirt", person.shirt);
        person.trousers = Color(p, "trousers", person.trousers);
        person.shoes = Color(p, "shoes", person.shoes);
        person.face_id = static_cast<int>(p.GetInt("face_id", person.face_id));
        person.script.start = Xy(p, "start");
        CheckFree(s.scene, p, "start", person.script.start, "the start");
        person.script.heading_rad = p.GetDouble("heading_deg", 0) * kDeg;
        const auto steps = p.GetMaps("script");
        for (std::size_t i = 0; i < steps.size(); ++i) {
            person.script.actions.push_back(ReadAction(steps[i], i));
            for (const Vector2d& w : person.script.actions.back().waypoints) {
                CheckFree(s.scene, steps[i], "walk", w, "waypoint");
            }
        }
        try {
            const Motion check(person.script);
            // A fallen body must come to rest on free floor.
            const PersonState end = check.At(check.EndTime());
            if (end.fallen) CheckFree(s.scene, p, "script", end.position, "the body after the fall");
        } catch (const Error& e) {
            p.Fail("script", e.what());
        }
        s.people.push_back(std::move(person));
    }
}

}  // namespace

Isometry3d LookAt(const Vector3d& position, const Vector3d& target) {
    const Vector3d z = (target - position).normalized();
    Vector3d x = z.cross(Vector3d::UnitZ());
    if (x.norm() < 1e-6) x = Vector3d::UnitX();
    x.normalize();
    const Vector3d y = z.cross(x);
    Isometry3d T = Isometry3d::Identity();
    T.linear().col(0) = x;
    T.linear().col(1) = y;
    T.linear().col(2) = z;
    T.translation() = position;
    return T;
}

Scenario ParseScenario(const std::string& text, const std::string& source) {
    const YamlMap root(io::internal::LoadYamlString(text, source), source, "");
    root.AllowOnly({"scenario", "description", "seed", "duration_s", "truth_rate_hz", "lights", "room",
                    "furniture", "clutter", "cameras", "people", "robot"});
    Scenario s;
    s.name = root.GetString("scenario");
    s.description = root.GetString("description", "");
    s.seed = static_cast<std::uint64_t>(root.GetInt("seed", 1));
    s.duration_s = root.GetDouble("duration_s");
    if (!(s.duration_s > 0 && s.duration_s <= kMaxScenarioDurationS)) root.Fail("duration_s", "must be in (0, 36000]");
    s.truth_rate_hz = root.GetDouble("truth_rate_hz", 30);
    if (!(s.truth_rate_hz > 0 && s.truth_rate_hz <= 240)) root.Fail("truth_rate_hz", "must be in (0, 240]");
    s.lights = root.GetBool("lights", true);
    const YamlMap room = root.GetMap("room");
    room.AllowOnly({"size", "height", "wall_color", "floor_color"});
    const Vector2d size = Xy(room, "size");
    const double height = room.GetDouble("height", 2.8);
    if (size.x() < 1 || size.y() < 1 || size.x() > 100 || size.y() > 100 || height < 2 || height > 10) {
        room.Fail("size", "the room must be 1..100 m wide and 2..10 m high");
    }
    Material walls, floor;
    walls.albedo = Color(room, "wall_color", {0.85f, 0.84f, 0.8f});
    walls.ir_albedo = 0.6f;
    floor.albedo = Color(room, "floor_color", {0.55f, 0.5f, 0.45f});
    floor.ir_albedo = 0.45f;
    s.scene = Scene::Room(size.x(), size.y(), height, walls, floor);
    if (root.Has("furniture")) {
        for (const YamlMap& f : root.GetMaps("furniture")) ReadFurniture(f, s.scene);
    }
    for (const YamlMap& c : root.GetMaps("cameras")) {
        s.cameras.push_back(ReadCamera(c, s));
        for (std::size_t i = 0; i + 1 < s.cameras.size(); ++i) {
            if (s.cameras[i].id == s.cameras.back().id) c.Fail("id", "camera id appears twice");
        }
    }
    if (s.cameras.empty()) root.Fail("cameras", "a scenario needs at least one camera");
    if (root.Has("robot")) {
        const YamlMap r = root.GetMap("robot");
        r.AllowOnly({"patrol", "speed_mps", "turn_rate", "drift_per_m"});
        RobotSpec robot;
        robot.patrol = Points(r, "patrol");
        for (const Vector2d& w : robot.patrol) CheckFree(s.scene, r, "patrol", w, "patrol waypoint");
        for (std::size_t i = 0; i < robot.patrol.size(); ++i) {
            const Vector2d& a = robot.patrol[i];
            const Vector2d& b = robot.patrol[(i + 1) % robot.patrol.size()];
            if (!SegmentFree(s.scene, a, b)) {
                r.Fail("patrol", fmt::format("the way from ({}, {}) to ({}, {}) is blocked", a.x(),
                                             a.y(), b.x(), b.y()));
            }
        }
        robot.speed_mps = r.GetDouble("speed_mps", 0.4);
        if (!(robot.speed_mps > 0.05 && robot.speed_mps < 3)) r.Fail("speed_mps", "must be in (0.05, 3)");
        robot.turn_rate = r.GetDouble("turn_rate", 0.8);
        if (!(robot.turn_rate > 0.05)) r.Fail("turn_rate", "must be > 0.05 rad/s");
        robot.drift_per_m = r.GetDouble("drift_per_m", 0.0);
        if (robot.drift_per_m < 0 || robot.drift_per_m > 0.2) r.Fail("drift_per_m", "must be in 0..0.2");
        s.robot = robot;
    }
    for (const CameraSpec& c : s.cameras) {
        if (c.mount == Mount::kRobot && !s.robot) {
            root.Fail("robot", fmt::format("camera '{}' is on a robot but the scenario has no robot", c.id));
        }
    }
    if (root.Has("people")) ReadPeople(root, s);
    // Clutter last, so that it keeps clear of the robot's way and of where people are.
    if (root.Has("clutter")) {
        std::vector<std::pair<Vector2d, Vector2d>> keep_clear;
        if (s.robot) {
            const auto& pts = s.robot->patrol;
            for (std::size_t i = 0; i < pts.size(); ++i) keep_clear.emplace_back(pts[i], pts[(i + 1) % pts.size()]);
        }
        for (const PersonSpec& p : s.people) {
            const Motion m(p.script);
            for (double t = 0; t <= std::min(m.EndTime(), s.duration_s) + 0.5; t += 0.5) {
                const Vector2d at = m.At(t).position;
                keep_clear.emplace_back(at, at);
            }
        }
        AddClutter(root.GetMap("clutter"), s.seed, s.scene, keep_clear);
    }
    return s;
}

Scenario LoadScenario(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) PERCEPT_THROW("{}: cannot open the scenario file", file.string());
    std::ostringstream text;
    text << in.rdbuf();
    return ParseScenario(text.str(), file.string());
}

}  // namespace percept::sim
