#include "percept/sim/Simulator.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Random.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

namespace percept::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

Stamp ToStamp(double t_s) { return kEpochNs + static_cast<Stamp>(std::llround(t_s * 1e9)); }

Eigen::Isometry3f ToFloat(const Isometry3d& T) {
    Eigen::Isometry3f f = Eigen::Isometry3f::Identity();
    f.linear() = T.linear().cast<float>();
    f.translation() = T.translation().cast<float>();
    return f;
}

}  // namespace

struct Simulator::CameraRuntime {
    CameraSpec spec;
    std::shared_ptr<const CameraInfo> info;
    std::unique_ptr<RayTable> rays;
    std::unique_ptr<RayTable> color_rays;  // only when color is at another resolution
    RenderBuffers static_layer, static_color_layer;
    bool has_static = false;
    Isometry3d T_world_or_base = Isometry3d::Identity();
    Stamp clock_offset_ns = 0;
};

Simulator::~Simulator() = default;

Simulator::Simulator(Scenario scenario, SimOptions options)
    : scenario_(std::move(scenario)), options_(options) {
    // Also for a duration set after parsing (a command's --duration).
    PERCEPT_ENSURE(scenario_.duration_s > 0 && scenario_.duration_s <= kMaxScenarioDurationS,
                   "scenario '{}': the duration must be in (0, {}] s, not {}", scenario_.name, kMaxScenarioDurationS,
                   scenario_.duration_s);
    network_.name = scenario_.name;
    // Static scenery.
    const auto& objects = scenario_.scene.objects();
    for (std::size_t i = 0; i < objects.size(); ++i) {
        Drawable d;
        d.shape = objects[i].shape;
        d.albedo = objects[i].material.albedo;
        d.ir_albedo = objects[i].material.ir_albedo;
        d.glass = objects[i].material.glass;
        d.object = static_cast<std::uint16_t>(i + 1);
        scene_items_.push_back(d);
    }
    for (const PersonSpec& p : scenario_.people) motions_.emplace_back(p.script);

    // Robot patrol timeline: turn in place towards the next waypoint, then drive to it.
    if (scenario_.robot) {
        const RobotSpec& r = *scenario_.robot;
        std::vector<Eigen::Vector2d> pts = r.patrol;
        if (pts.size() == 1) pts.push_back(pts[0] + Eigen::Vector2d(0.01, 0));
        double t = 0, dist = 0;
        const Eigen::Vector2d d0 = pts[1] - pts[0];
        double yaw = std::atan2(d0.y(), d0.x());
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const Eigen::Vector2d a = pts[i], b = pts[(i + 1) % pts.size()];
            const Eigen::Vector2d v = b - a;
            const double yaw_to = std::atan2(v.y(), v.x());
            const double turn = std::abs(std::remainder(yaw_to - yaw, 2 * kPi));
            Leg leg{t, t + turn / r.turn_rate, 0, a, b, yaw, yaw + std::remainder(yaw_to - yaw, 2 * kPi), dist};
            leg.t1 = leg.t_turned + v.norm() / r.speed_mps;
            t = leg.t1;
            dist += v.norm();
            yaw = leg.yaw_to;
            legs_.push_back(leg);
        }
        cycle_s_ = t;
        cycle_dist_ = dist;
    }

    // Cameras.
    for (std::size_t c = 0; c < scenario_.cameras.size(); ++c) {
        auto rt = std::make_unique<CameraRuntime>();
        rt->spec = scenario_.cameras[c];
        const CameraSpec& spec = rt->spec;
        CameraInfo info;
        info.id = spec.id;
        info.sensor = spec.sensor.name;
        info.rate_hz = spec.rate_hz;
        info.has_depth = true;
        info.has_ir = spec.ir && spec.sensor.has_ir;
        info.has_color = spec.color;
        info.depth = spec.sensor.depth;
        if (spec.color) {
            info.color = spec.color_width > 0 ? spec.sensor.depth.Resized(spec.color_width, spec.color_height)
                                              : spec.sensor.depth;
        }
        info.mount = spec.mount;
        rt->T_world_or_base = LookAt(spec.position, spec.look_at);
        info.T_world_cam = rt->T_world_or_base;
        info.depth_unit_m = 0.001;
        rt->info = std::make_shared<const CameraInfo>(info);
        network_.cameras.push_back(info);
        rt->rays = std::make_unique<RayTable>(spec.sensor.depth);
        if (spec.color && spec.color_width > 0 &&
            (spec.color_width != spec.sensor.depth.width() || spec.color_height != spec.sensor.depth.height())) {
            rt->color_rays = std::make_unique<RayTable>(*info.color);
        }
        rt->clock_offset_ns = static_cast<Stamp>(std::llround(spec.clock_offset_ms * 1e6));

        // A camera must see something within its range.
        const RayTable coarse(spec.sensor.depth.Resized(32, 24));
        RenderBuffers probe;
        probe.Reset(32, 24);
        sim::Render(coarse, ToFloat(CameraPose(c, 0.0).inverse()), scene_items_, probe);
        int seen = 0;
        for (float z : probe.z) seen += z >= spec.sensor.min_range_m && z <= spec.sensor.max_range_m;
        if (seen < 0.1 * probe.size()) {
            PERCEPT_THROW("{}: camera '{}' sees nothing within its {}-{} m range ({}% of its view); "
                          "check position and look_at",
                          spec.where, spec.id, spec.sensor.min_range_m, spec.sensor.max_range_m,
                          100 * seen / static_cast<int>(probe.size()));
        }
        if (spec.mount == Mount::kFixed) {
            const Eigen::Isometry3f T = ToFloat(rt->T_world_or_base.inverse());
            rt->static_layer.Reset(spec.sensor.depth.width(), spec.sensor.depth.height());
            sim::Render(*rt->rays, T, scene_items_, rt->static_layer);
            if (rt->color_rays) {
                rt->static_color_layer.Reset(info.color->width(), info.color->height());
                sim::Render(*rt->color_rays, T, scene_items_, rt->static_color_layer);
            }
            rt->has_static = true;
        }

        // Capture times.
        Rng rng(SubSeed(scenario_.seed, 1, c));
        const double period = 1.0 / spec.rate_hz;
        const double phase = rng.Uniform(0, period);
        for (std::int64_t k = 0;; ++k) {
            const double jitter = std::clamp(rng.Gaussian(0, spec.jitter_ms * 1e-3), -0.3 * period, 0.3 * period);
            const double t = phase + k * period + jitter;
            if (phase + k * period >= scenario_.duration_s) break;
            if (rng.Chance(spec.drop_rate) || t < 0 || t >= scenario_.duration_s) continue;
            events_.push_back({t, c, k});
        }
        cameras_.push_back(std::move(rt));
    }
    std::stable_sort(events_.begin(), events_.end(),
                     [](const Event& a, const Event& b) { return a.t < b.t; });
}

Isometry3d Simulator::RobotPose(double t, bool estimated) const {
    if (legs_.empty()) return Isometry3d::Identity();
    const double cycles = std::floor(t / cycle_s_);
    const double local = t - cycles * cycle_s_;
    auto leg = std::upper_bound(legs_.begin(), legs_.end(), local,
                                [](double x, const Leg& l) { return x < l.t1; });
    if (leg == legs_.end()) leg = legs_.end() - 1;
    double yaw, dist;
    Eigen::Vector2d p;
    if (local < leg->t_turned) {
        const double s = (local - leg->t0) / std::max(1e-9, leg->t_turned - leg->t0);
        yaw = leg->yaw_from + s * (leg->yaw_to - leg->yaw_from);
        p = leg->from;
        dist = leg->dist0;
    } else {
        const double s = std::clamp((local - leg->t_turned) / std::max(1e-9, leg->t1 - leg->t_turned), 0.0, 1.0);
        yaw = leg->yaw_to;
        p = leg->from + s * (leg->to - leg->from);
        dist = leg->dist0 + s * (leg->to - leg->from).norm();
    }
    dist += cycles * cycle_dist_;
    if (estimated && scenario_.robot->drift_per_m > 0) {
        // Odometry drift grows with the distance driven, in a slowly turning direction.
        Rng rng(SubSeed(scenario_.seed, 3));
        const double phi = rng.Uniform(0, 2 * kPi), k = scenario_.robot->drift_per_m;
        p += k * dist * Eigen::Vector2d(std::cos(0.21 * dist + phi), std::sin(0.17 * dist + phi));
        yaw += 0.5 * k * dist * std::sin(0.13 * dist + phi);
    }
    return PlanarPose(p.x(), p.y(), yaw);
}

Isometry3d Simulator::CameraPose(std::size_t c, double t) const {
    const CameraSpec& spec = scenario_.cameras[c];
    const Isometry3d T = LookAt(spec.position, spec.look_at);
    return spec.mount == Mount::kFixed ? T : RobotPose(t) * T;
}

std::vector<Drawable> Simulator::PeopleAt(double t, std::vector<PersonNow>* states) const {
    std::vector<Drawable> items;
    for (std::size_t p = 0; p < scenario_.people.size(); ++p) {
        const PersonState ps = motions_[p].At(t);
        if (!ps.present) {
            if (states) states->emplace_back();
            continue;
        }
        const PersonSpec& spec = scenario_.people[p];
        BodyState body = Pose(spec.shape, ps.pose);
        for (const BodyShapePart& part : body.parts) {
            Drawable d;
            d.shape = part.shape;
            const Eigen::Vector3f slots[5] = {spec.skin, spec.hair, spec.shirt, spec.trousers, spec.shoes};
            d.albedo = slots[part.color_slot];
            d.ir_albedo = 0.35f + 0.4f * d.albedo.mean();
            d.label = static_cast<std::uint8_t>(part.part);
            d.right_label = static_cast<std::uint8_t>(part.right_part);
            d.end_label = static_cast<std::uint8_t>(part.end_part);
            d.end_radius = part.end_radius;
            if (part.part == BodyPart::kHeadLeft) {
                d.has_top = true;
                d.top_albedo = spec.hair;
            }
            d.person = static_cast<std::uint8_t>(std::min<std::size_t>(p + 1, 255));
            items.push_back(d);
        }
        if (states) states->push_back({std::move(body), ps.fallen});
    }
    return items;
}

SimFrame Simulator::Render(std::size_t c, std::int64_t index, double t) const {
    SimFrame out;
    RenderInto(c, index, t, out);
    return out;
}

void Simulator::RenderInto(std::size_t c, std::int64_t index, double t, SimFrame& out) const {
    const CameraRuntime& rt = *cameras_[c];
    const CameraSpec& spec = rt.spec;
    const Isometry3d T_world_cam = CameraPose(c, t);
    const Eigen::Isometry3f T_cam_world = ToFloat(T_world_cam.inverse());
    std::vector<PersonNow> bodies;
    const std::vector<Drawable> people = PeopleAt(t, &bodies);

    // Scratch buffers are reused by each thread: a fresh 6 MB allocation per frame costs more
    // (page faults) than rendering the people.
    thread_local RenderBuffers buf, cbuf;
    if (rt.has_static) {
        buf = rt.static_layer;
    } else {
        buf.Reset(spec.sensor.depth.width(), spec.sensor.depth.height());
        sim::Render(*rt.rays, T_cam_world, scene_items_, buf);
    }
    sim::Render(*rt.rays, T_cam_world, people, buf);

    Frame& f = out.frame;
    f.camera = rt.info;
    f.camera_id = spec.id;
    f.index = index;
    f.stamp_ns = ToStamp(t) + rt.clock_offset_ns;
    f.T_world_cam = T_world_cam;
    Rng rng(SubSeed(scenario_.seed, 2, c, static_cast<std::uint64_t>(index)));
    SensorOutput so;
    so.depth = &f.depth;
    if (rt.info->has_ir) so.ir = &f.ir;
    else f.ir = IrImage();
    if (spec.color && !rt.color_rays) so.color = &f.color;
    if (!spec.color) f.color = ColorImage();
    Sense(spec.sensor, buf, rt.info->depth_unit_m, rng, so);
    if (rt.color_rays) {
        if (rt.has_static) {
            cbuf = rt.static_color_layer;
        } else {
            cbuf.Reset(rt.info->color->width(), rt.info->color->height());
            sim::Render(*rt.color_rays, T_cam_world, scene_items_, cbuf);
        }
        sim::Render(*rt.color_rays, T_cam_world, people, cbuf);
        SensorOutput co;
        co.color = &f.color;
        Sense(spec.sensor, cbuf, rt.info->depth_unit_m, rng, co);
    }

    // Ground truth in this camera.
    CameraTruthFrame& truth = out.truth;
    truth.people.clear();
    truth.index = index;
    truth.stamp_ns = f.stamp_ns;
    truth.true_ns = ToStamp(t);
    const int w = buf.width, h = buf.height;
    if (options_.labels) {
        truth.parts.Resize(w, h);
        truth.person_ids.Resize(w, h);
        std::copy(buf.label.begin(), buf.label.end(), truth.parts.data());
        std::copy(buf.person.begin(), buf.person.end(), truth.person_ids.data());
    }
    const Intrinsics& K = *rt.info->depth;
    const Isometry3d T_cam = T_world_cam.inverse();
    // One pass over the person mask: pixel counts and boxes of everyone.
    const std::size_t np = scenario_.people.size();
    std::vector<std::array<int, 5>> boxes(np, {0, w, h, -1, -1});  // count, x0, y0, x1, y1
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* row = buf.person.data() + static_cast<std::size_t>(y) * w;
        for (int x = 0; x < w; ++x) {
            if (row[x] == 0 || row[x] > np) continue;
            auto& b = boxes[row[x] - 1];
            ++b[0];
            b[1] = std::min(b[1], x);
            b[2] = std::min(b[2], y);
            b[3] = std::max(b[3], x);
            b[4] = std::max(b[4], y);
        }
    }
    for (std::size_t p = 0; p < np; ++p) {
        if (bodies[p].body.parts.empty()) continue;  // not present
        PersonProjection pp;
        pp.id = scenario_.people[p].id;
        pp.fallen = bodies[p].fallen;
        const std::uint8_t mark = static_cast<std::uint8_t>(std::min<std::size_t>(p + 1, 255));
        pp.pixels = boxes[p][0];
        if (pp.pixels > 0) pp.bbox = {boxes[p][1], boxes[p][2], boxes[p][3], boxes[p][4]};
        for (int j = 0; j < kNumJoints; ++j) {
            const Eigen::Vector3d pc = T_cam * bodies[p].body.joints.joints[j].position;
            JointProjection& jp = pp.joints[j];
            jp.depth_m = pc.z();
            if (pc.z() <= 0.05) continue;
            jp.pixel = K.Project(pc);
            if (!K.Contains(jp.pixel)) continue;
            const int u = static_cast<int>(std::lround(jp.pixel.x()));
            const int v = static_cast<int>(std::lround(jp.pixel.y()));
            const std::size_t i = static_cast<std::size_t>(std::clamp(v, 0, h - 1)) * w + std::clamp(u, 0, w - 1);
            // Seen when the surface at its pixel is this person's, within a body's thickness.
            const bool own = buf.person[i] == mark && std::abs(buf.z[i] - pc.z()) < 0.3;
            jp.state = own ? JointProjection::kVisible : JointProjection::kOccluded;
        }
        if (pp.pixels > 0 || std::any_of(pp.joints.begin(), pp.joints.end(), [](const JointProjection& jp) {
                return jp.state != JointProjection::kOutside;
            })) {
            truth.people.push_back(pp);
        }
    }
}

std::optional<SimFrame> Simulator::Next() {
    if (next_event_ >= events_.size()) return std::nullopt;
    const Event& e = events_[next_event_++];
    return Render(e.camera, e.index, e.t);
}

std::optional<Simulator::Capture> Simulator::NextCapture() {
    if (next_event_ >= events_.size()) return std::nullopt;
    const Event& e = events_[next_event_++];
    return Capture{e.t, e.camera, e.index};
}

GroundTruthFrame Simulator::TruthAt(double t) const {
    GroundTruthFrame g;
    g.stamp_ns = ToStamp(t);
    for (std::size_t p = 0; p < scenario_.people.size(); ++p) {
        const PersonState ps = motions_[p].At(t);
        if (!ps.present) continue;
        PersonTruth pt;
        pt.id = scenario_.people[p].id;
        pt.name = scenario_.people[p].name;
        pt.fallen = ps.fallen;
        pt.position = Eigen::Vector3d(ps.position.x(), ps.position.y(), 0.0);
        pt.skeleton = Pose(scenario_.people[p].shape, ps.pose).joints;
        g.people.push_back(std::move(pt));
    }
    return g;
}

Simulator::WriteStats Simulator::WriteRecording(
    const std::filesystem::path& dir, const io::RecordingWriterOptions& options, int threads,
    const std::function<void(std::size_t, std::size_t)>& progress) {
    const auto start = std::chrono::steady_clock::now();
    io::RecordingWriter writer(dir, network_, options);
    // World truth, robot poses and the map first (cheap).
    const auto truth_frames = static_cast<long>(std::ceil(scenario_.duration_s * scenario_.truth_rate_hz - 1e-9));
    for (long i = 0; i < truth_frames; ++i) writer.WriteGroundTruth(TruthAt(i / scenario_.truth_rate_hz));
    if (scenario_.robot) {
        Trajectory truth;
        const auto poses = static_cast<long>(std::ceil((scenario_.duration_s + 0.2) * 50));
        for (long i = 0; i < poses; ++i) {
            const double t = i / 50.0;
            writer.WriteRobotPose(ToStamp(t), RobotPose(t, true));
            truth.Append(ToStamp(t), RobotPose(t, false));
        }
        writer.WriteTrajectory("groundtruth/robot.csv", truth);
    }
    writer.WriteMap(Map());

    // Frames: each worker takes whole cameras, so every camera's frames are written in order.
    const int n = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::vector<Event>> per_camera(cameras_.size());
    for (const Event& e : events_) per_camera[e.camera].push_back(e);
    // Balance: hand cameras out to workers largest first.
    std::atomic<std::size_t> next_camera{0}, done{0};
    std::mutex error_mutex;
    std::string error;
    auto work = [&] {
        while (true) {
            const std::size_t c = next_camera.fetch_add(1);
            if (c >= cameras_.size()) return;
            SimFrame f;  // reused: its buffers stop being allocated after the first frame
            for (const Event& e : per_camera[c]) {
                {
                    std::lock_guard<std::mutex> lock(error_mutex);
                    if (!error.empty()) return;
                }
                try {
                    RenderInto(e.camera, e.index, e.t, f);
                    writer.Write(f.frame);
                    writer.WriteCameraTruth(f.frame.camera_id, f.truth);
                } catch (const std::exception& ex) {
                    std::lock_guard<std::mutex> lock(error_mutex);
                    if (error.empty()) error = ex.what();
                    return;
                }
                done.fetch_add(1);
            }
        }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < std::min<int>(n, static_cast<int>(cameras_.size())); ++i) pool.emplace_back(work);
    while (progress && done.load() < events_.size()) {
        {
            std::lock_guard<std::mutex> lock(error_mutex);
            if (!error.empty()) break;
        }
        progress(done.load(), events_.size());
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        bool all_idle = next_camera.load() >= cameras_.size() && done.load() >= events_.size();
        if (all_idle) break;
    }
    for (std::thread& t : pool) t.join();
    if (!error.empty()) PERCEPT_THROW("simulation failed: {}", error);
    writer.Close();
    if (progress) progress(done.load(), events_.size());
    WriteStats stats;
    stats.frames = done.load();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

}  // namespace percept::sim
