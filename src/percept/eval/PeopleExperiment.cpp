#include "percept/eval/PeopleExperiment.hpp"

#include "percept/core/Error.hpp"
#include "percept/eval/SimSource.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/track/Hungarian.hpp"

#include <fmt/format.h>

#include <map>
#include <mutex>

namespace percept::eval {
namespace {

// A person this camera should detect: enough visible joints, the head among them, standing.
bool ShouldDetect(const PersonProjection& p, int min_joints) {
    int n = 0;
    bool head = false;
    for (int j = 0; j < kNumCocoJoints; ++j) {
        const bool v = p.joints[j].state == JointProjection::kVisible;
        n += v;
        if (j <= static_cast<int>(Joint::kRightEar)) head = head || v;
    }
    return n >= min_joints && head && !p.fallen;
}

bool SeenAtAll(const PersonProjection& p) {
    for (int j = 0; j < kNumCocoJoints; ++j)
        if (p.joints[j].state == JointProjection::kVisible) return true;
    return p.pixels > 0;
}

}  // namespace

PeopleExperimentResult RunPeopleExperiment(const PeopleExperimentConfig& config,
                                           const std::function<void(const std::string&)>& progress) {
    sim::Scenario scenario = sim::LoadScenario(config.scenario);
    if (config.duration_s > 0) scenario.duration_s = config.duration_s;
    PeopleExperimentResult result;
    result.scenario_name = scenario.name;
    result.duration_s = scenario.duration_s;
    result.dark = !scenario.lights;
    sim::SimOptions so;
    so.labels = false;
    sim::Simulator simulator(std::move(scenario), so);
    const NetworkInfo& network = simulator.network();
    PERCEPT_ENSURE(config.reference_camera < network.cameras.size(), "reference camera {} of {} cameras",
                   config.reference_camera, network.cameras.size());
    std::map<std::string, std::size_t> index_of;
    for (std::size_t i = 0; i < network.cameras.size(); ++i) {
        index_of[network.cameras[i].id] = i;
        result.cameras.push_back(network.cameras[i].id);
    }
    result.per_camera.resize(network.cameras.size());
    if (progress)
        progress(fmt::format("'{}': {} frames of {} cameras, {:.0f} s", result.scenario_name, simulator.FrameCount(),
                             network.cameras.size(), result.duration_s));

    pipeline::PipelineConfig pc = config.pipeline;
    pc.deterministic = true;
    pc.people_detection = true;
    // camera -> frame index -> truth (people projections only)
    std::mutex mutex;
    std::map<std::size_t, std::map<std::int64_t, CameraTruthFrame>> truth;
    pipeline::RunHooks hooks;
    hooks.on_frame = [&](const pipeline::SourceFrame& f) {
        if (!f.truth) return;
        CameraTruthFrame t;
        t.index = f.truth->index;
        t.stamp_ns = f.truth->stamp_ns;
        t.true_ns = f.truth->true_ns;
        t.people = f.truth->people;
        // A joint counts as seen only where the depth image measured it (people beyond the
        // sensor's range are in the color image but not in the cloud).
        const DepthImage& depth = f.frame.depth;
        for (auto& p : t.people)
            for (auto& j : p.joints) {
                if (j.state != JointProjection::kVisible) continue;
                const int u = static_cast<int>(j.pixel.x()), v = static_cast<int>(j.pixel.y());
                if (depth.empty() || u < 0 || v < 0 || u >= depth.width() || v >= depth.height() ||
                    depth.data()[std::size_t(v) * depth.width() + u] == 0)
                    j.state = JointProjection::kOccluded;
            }
        std::lock_guard lock(mutex);
        truth[index_of.at(f.frame.camera_id)][t.index] = std::move(t);
    };
    EvalConfig ec;
    ec.match_threshold_m = config.match_m;
    MotAccumulator mot(ec);
    std::map<std::int64_t, Stamp> last_seen;  // person -> true time some camera should have detected them
    const pipeline::Master* master_ptr = nullptr;
    auto on_processed = [&](const NodeOutput& out, const track::SkeletonTracker&) {
        const auto ci = index_of.find(out.camera_id);
        if (ci == index_of.end()) return;
        std::lock_guard lock(mutex);
        auto& cam_truth = truth[ci->second];
        const auto it = cam_truth.find(out.frame_index);
        if (it == cam_truth.end()) return;
        const CameraTruthFrame& t = it->second;
        const GroundTruthFrame world = simulator.TruthAt(ToSeconds(t.true_ns - sim::kEpochNs));
        // 1. This camera's detections.
        std::vector<int> state(world.people.size(), 0);  // 0 unseen, 1 don't care, 2 should detect
        for (std::size_t i = 0; i < world.people.size(); ++i)
            for (const auto& pp : t.people)
                if (pp.id == world.people[i].id)
                    state[i] = ShouldDetect(pp, config.min_visible_joints) ? 2 : SeenAtAll(pp) ? 1 : 0;
        DetectionCounts& dc = result.per_camera[ci->second];
        ++dc.frames;
        std::vector<bool> matched(world.people.size(), false);
        if (!out.detections.empty() && !world.people.empty()) {
            Eigen::MatrixXd cost(static_cast<Eigen::Index>(out.detections.size()),
                                 static_cast<Eigen::Index>(world.people.size()));
            for (std::size_t d = 0; d < out.detections.size(); ++d) {
                const Eigen::Vector2d p = (out.T_world_cam * out.detections[d].top_cam).head<2>();
                for (std::size_t i = 0; i < world.people.size(); ++i)
                    cost(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(i)) =
                        (p - world.people[i].position.head<2>()).norm();
            }
            std::vector<bool> det_used(out.detections.size(), false);
            for (const auto& [d, i] : track::AssignWithGate(cost, config.match_m)) {
                if (state[static_cast<std::size_t>(i)] == 0) continue;  // a person out of view: false positive
                det_used[static_cast<std::size_t>(d)] = true;
                matched[static_cast<std::size_t>(i)] = true;
                if (state[static_cast<std::size_t>(i)] == 2) ++dc.tp;
            }
            for (bool u : det_used) dc.fp += !u;
        } else {
            dc.fp += out.detections.size();
        }
        for (std::size_t i = 0; i < world.people.size(); ++i) {
            if (state[i] == 2) {
                last_seen[world.people[i].id] = t.true_ns;
                if (!matched[i]) ++dc.fn;
            }
        }
        // 2. The master's tracks, at the reference camera's frames.
        if (ci->second != config.reference_camera || !master_ptr) return;
        const std::vector<Track> tracks = master_ptr->PeopleTracks(out.stamp_ns);
        std::vector<std::int64_t> pid, tid;
        std::vector<bool> care;
        for (const auto& p : world.people) {
            pid.push_back(p.id);
            const auto s = last_seen.find(p.id);
            care.push_back(s != last_seen.end() && ToSeconds(t.true_ns - s->second) < 0.3);
        }
        for (const auto& tr : tracks) tid.push_back(tr.id);
        mot.Add(t.true_ns, pid, care, tid, [&](std::size_t i, std::size_t k) {
            return (world.people[i].position.head<2>() - tracks[k].position.head<2>()).norm();
        });
        // Truth older than this frame is no longer needed.
        for (auto& [c, frames] : truth)
            while (!frames.empty() && frames.begin()->second.true_ns + 2'000'000'000 < t.true_ns) frames.erase(frames.begin());
    };
    pipeline::Master master(network, pc, on_processed);
    master_ptr = &master;
    eval::SimSource source(simulator);
    std::size_t reported = 0;
    hooks.progress = [&](std::size_t done, std::size_t total) {
        if (!progress || !total || done * 5 / total == reported) return;
        reported = done * 5 / total;
        progress(fmt::format("'{}': {} of {} frames", result.scenario_name, done, total));
    };
    result.run = pipeline::RunPipeline(source, pc, master, hooks);
    result.frames = result.run.frames;
    for (const auto& n : result.run.nodes) result.detect_seconds += n.detect_seconds;
    for (const auto& c : result.per_camera) result.all += c;
    result.mot = mot.mot();
    result.tracks_confirmed = master.people_tracker().stats().confirmed;
    return result;
}

std::string PeopleMarkdownReport(const std::vector<PeopleExperimentResult>& results) {
    std::string md;
    md += "| scenario | image | cameras | precision | recall | MOTA | MOTP | ID switches (after absence) | misses | false "
          "positives | tracks |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : results)
        md += fmt::format("| {} ({:.0f} s) | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.0f} mm | {} ({}) | {} | {} | {} |\n",
                          r.scenario_name, r.duration_s, r.dark ? "IR" : "color", r.cameras.size(), r.all.Precision(),
                          r.all.Recall(), r.mot.Mota(), 1000 * r.mot.MotpM(), r.mot.id_switches,
                          r.mot.id_switches_after_absence, r.mot.misses, r.mot.false_positives, r.tracks_confirmed);
    for (const auto& r : results) {
        md += fmt::format("\n**{}**: per camera ({} person-instants to detect; CLEAR MOT over {} instants, {} "
                          "person-instants; detection {:.2f} ms a frame)\n\n",
                          r.scenario_name, r.all.tp + r.all.fn, r.mot.frames, r.mot.ground_truth,
                          r.frames ? 1000 * r.detect_seconds / double(r.frames) : 0.0);
        md += "| camera | frames | true pos. | false pos. | missed | precision | recall |\n|---|---|---|---|---|---|---|\n";
        for (std::size_t c = 0; c < r.cameras.size(); ++c) {
            const auto& d = r.per_camera[c];
            md += fmt::format("| {} | {} | {} | {} | {} | {:.3f} | {:.3f} |\n", r.cameras[c], d.frames, d.tp, d.fp,
                              d.fn, d.Precision(), d.Recall());
        }
    }
    return md;
}

}  // namespace percept::eval
