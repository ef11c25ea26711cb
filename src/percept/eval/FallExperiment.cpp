#include "percept/eval/FallExperiment.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/core/Error.hpp"
#include "percept/fall/FallPipeline.hpp"
#include "percept/io/Recording.hpp"
#include "percept/sim/Simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <map>
#include <memory>
#include <numeric>
#include <optional>

namespace percept::eval {
namespace {

// Scores one frame's candidates by location (Sec. 6.3: a detection within match_m of a lying
// person's centre is a hit). `accepted[i]`, `position[i]` per candidate.
void ScoreByLocation(const train::FallFrame& f, const std::vector<bool>& accepted,
                     const std::vector<Eigen::Vector3d>& position, const std::vector<float>& score, double match_m,
                     BinaryCounts& counts) {
    std::vector<std::size_t> order(accepted.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
    std::vector<bool> used(f.lying.size(), false);
    auto nearest = [&](const Eigen::Vector3d& p) {
        int best = -1;
        double d = match_m;
        for (std::size_t k = 0; k < f.lying.size(); ++k) {
            const double dk = (f.lying[k].position - p).head<2>().norm();
            if (dk <= d) d = dk, best = static_cast<int>(k);
        }
        return best;
    };
    auto near_unseen = [&](const Eigen::Vector3d& p) {
        return std::any_of(f.lying_unseen.begin(), f.lying_unseen.end(),
                           [&](const Eigen::Vector3d& q) { return (q - p).head<2>().norm() <= match_m; });
    };
    for (std::size_t i : order) {
        const int k = nearest(position[i]);
        if (accepted[i]) {
            if (k >= 0 && !used[static_cast<std::size_t>(k)]) {
                used[static_cast<std::size_t>(k)] = true;
                ++counts.tp;
            } else if (k < 0 && near_unseen(position[i])) {
                // a barely visible lying person: neither a hit nor a false alarm
            } else {
                ++counts.fp;
            }
        } else if (k < 0) {
            ++counts.tn;
        }
    }
    for (bool u : used) counts.fn += !u;
}

}  // namespace

FallStageScores& FallStageScores::operator+=(const FallStageScores& o) {
    classifier1 += o.classifier1, classifier2 += o.classifier2, single_view += o.single_view;
    single_view_map += o.single_view_map, baseline += o.baseline;
    frames += o.frames, lying_seen += o.lying_seen;
    miss_no_cluster += o.miss_no_cluster, miss_dense += o.miss_dense, miss_rejected += o.miss_rejected;
    return *this;
}

FallStageScores EvaluateFall(const std::vector<train::FallFrame>& frames, const train::FallModels& models,
                             const fall::FallDetectorConfig& detector_config, const fall::MapVerifier* map,
                             const train::FallTrainingConfig& config) {
    FallStageScores s;
    fall::FallDetector detector(detector_config, models.patch, models.cluster);
    for (const train::FallFrame& f : frames) {
        ++s.frames;
        s.lying_seen += f.lying.size();
        fall::FallResult r = f.segmented;
        detector.Classify(r);
        for (std::size_t i = 0; i < r.patches.size(); ++i)
            if (f.patch_label[i] >= 0) s.classifier1.Add(r.patches[i].positive, f.patch_label[i] == 1);
        std::vector<bool> acc, acc_map;
        std::vector<Eigen::Vector3d> pos;
        std::vector<float> score;
        for (const auto& c : r.candidates) {
            const auto [person, frac] = train::MajorityPerson(f, train::CandidatePoints(r, c));
            if (person >= 0 && frac >= 0.5) s.classifier2.Add(c.accepted, true);
            else if (frac <= 0.2) s.classifier2.Add(c.accepted, false);
            acc.push_back(c.accepted);
            pos.push_back(c.position);
            score.push_back(c.score);
            acc_map.push_back(c.accepted &&
                              (!map || map->Check(f.T_map_floor * c.position) == fall::MapVerdict::kFree));
        }
        ScoreByLocation(f, acc, pos, score, config.match_m, s.single_view);
        for (const auto& person : f.lying) {
            auto near = [&](const Eigen::Vector3d& p) { return (p - person.position).head<2>().norm() <= config.match_m; };
            bool hit = false, rejected = false;
            for (const auto& c : r.candidates)
                if (near(c.position)) (c.accepted ? hit : rejected) = true;
            if (hit) continue;
            if (rejected) ++s.miss_rejected;
            else if (std::any_of(r.dropped_positions.begin(), r.dropped_positions.end(), near)) ++s.miss_dense;
            else ++s.miss_no_cluster;
        }
        ScoreByLocation(f, acc_map, pos, score, config.match_m, s.single_view_map);
        if (models.baseline) {
            acc.clear(), pos.clear(), score.clear();
            for (const auto& b : fall::BaselineDetect(f.segmented, config.baseline, models.baseline.get())) {
                acc.push_back(b.accepted);
                pos.push_back(b.position);
                score.push_back(b.score);
            }
            ScoreByLocation(f, acc, pos, score, config.match_m, s.baseline);
        }
    }
    return s;
}

sim::Scenario PatrolVariant(sim::Scenario s, int k) {
    s.seed += static_cast<std::uint64_t>(k);
    if (s.robot && !s.robot->patrol.empty() && k > 0) {
        auto& w = s.robot->patrol;
        std::rotate(w.begin(), w.begin() + static_cast<std::ptrdiff_t>((3 * static_cast<std::size_t>(k)) % w.size()),
                    w.end());
    }
    s.name += fmt::format(" (patrol {})", k + 1);
    return s;
}

PatrolResult RunFallPatrol(sim::Scenario scenario, const train::FallModels& models, const PatrolConfig& config,
                           const std::function<void(const std::string&)>& progress) {
    PERCEPT_ENSURE(scenario.robot.has_value(), "scenario '{}' has no robot: a patrol needs one", scenario.name);
    PERCEPT_ENSURE(config.frame_step >= 1, "frame_step must be >= 1");
    if (config.duration_s > 0) scenario.duration_s = config.duration_s;
    PatrolResult res;
    res.scenario = scenario.name;
    std::size_t cam_index = scenario.cameras.size();
    for (std::size_t c = 0; c < scenario.cameras.size(); ++c)
        if (scenario.cameras[c].mount == Mount::kRobot) {
            cam_index = c;
            break;
        }
    PERCEPT_ENSURE(cam_index < scenario.cameras.size(), "scenario '{}' has no robot-mounted camera", scenario.name);
    sim::Simulator sim(std::move(scenario), sim::SimOptions{.labels = false});
    const CameraInfo& cam = sim.network().cameras[cam_index];
    cloud::CloudConfig cc;
    cc.depth_unit_m = cam.depth_unit_m;
    cloud::CloudGenerator gen(*cam.depth, cc);
    std::optional<fall::MapVerifier> map;
    if (config.use_map) map.emplace(sim.Map(), config.map);
    fall::FallPipeline pipe(fall::FallDetector(config.detector, models.patch, models.cluster), std::move(map),
                            config.validator);
    PointCloud cloud;
    sim::SimFrame sf;
    std::size_t seen = 0;
    double detect_ms = 0;
    while (auto cap = sim.NextCapture()) {
        if (cap->camera != cam_index) continue;
        if (seen++ % static_cast<std::size_t>(config.frame_step) != 0) continue;
        sim.RenderInto(cap->camera, cap->index, cap->t_s, sf);
        gen.Process(sf.frame.depth, nullptr, nullptr, cloud);
        // The detector works in the robot's base frame; the map through the localized pose
        // (or the drifting odometry).
        const Isometry3d T_world_base = sim.RobotPose(cap->t_s);
        const Isometry3d T_base_cam = T_world_base.inverse() * sf.frame.T_world_cam;
        const Isometry3d T_map_base = config.localized ? T_world_base : sim.RobotPose(cap->t_s, true);
        const auto step = pipe.Process(cloud, T_base_cam, T_map_base, sf.frame.stamp_ns);
        res.mean_times += step.result.times;
        detect_ms += step.detect_ms;
        if (progress && pipe.frames() % 200 == 0)
            progress(fmt::format("{}: {} frames, {} detections, {} confirmed", res.scenario, pipe.frames(),
                                 pipe.detections(), pipe.validator().confirmed().size()));
    }
    pipe.Finish();
    res.frames = pipe.frames(), res.detections = pipe.detections(), res.map_rejected = pipe.map_rejected();
    res.reports = pipe.validator().confirmed();
    res.mean_detect_ms = res.frames ? detect_ms / double(res.frames) : 0;
    if (res.frames) res.mean_times *= 1.0 / double(res.frames);
    // Score against the people lying at the end.
    const GroundTruthFrame truth = sim.TruthAt(sim.scenario().duration_s);
    std::vector<Eigen::Vector3d> lying;
    for (const PersonTruth& p : truth.people) {
        if (!p.fallen) continue;
        lying.push_back(p.position);  // the pelvis on the floor
    }
    res.lying = lying.size();
    std::vector<int> hits(lying.size(), 0);
    for (const auto& rep : res.reports) {
        int best = -1;
        double d = config.match_m;
        for (std::size_t k = 0; k < lying.size(); ++k) {
            const double dk = (lying[k] - rep.location).head<2>().norm();
            if (dk <= d) d = dk, best = static_cast<int>(k);
        }
        if (best >= 0) ++hits[static_cast<std::size_t>(best)];
        else ++res.false_positives;
    }
    for (int h : hits) res.found_once += h == 1, res.found_twice += h > 1;
    return res;
}

std::vector<train::FallFrame> MakeFallFrames(const std::vector<train::SceneFamily>& families, std::uint64_t seed,
                                             int n, const train::FallDataConfig& data, const FallProgress& progress) {
    std::vector<train::FallFrame> all;
    for (auto f : families) {
        auto part = train::MakeFallFrames(f, seed, n, data, [&](const std::string& s) {
            if (progress) progress(s, true);
        });
        std::move(part.begin(), part.end(), std::back_inserter(all));
    }
    return all;
}

FallSplitResult RunFallSplit(const FallSplitConfig& c, const FallProgress& progress) {
    const std::uint64_t test_end = c.test_seed + static_cast<std::uint64_t>(c.test_scenes);
    const std::uint64_t train_end = c.first_seed + static_cast<std::uint64_t>(c.scenes);
    if (!(test_end <= c.first_seed || c.test_seed >= train_end))
        PERCEPT_THROW("test scenes {}..{} overlap the training scenes {}..{}", c.test_seed, test_end - 1, c.first_seed,
                      train_end - 1);
    const auto line = [&](const std::string& s) {
        if (progress) progress(s, false);
    };
    auto train = MakeFallFrames({c.train_family}, c.first_seed, c.scenes, c.data, progress);
    // Extra negatives from rooms with nobody in them (the seed's NYU Depth v2 frames).
    auto neg = MakeFallFrames({train::SceneFamily::kNegatives}, c.first_seed, c.scenes / 2, c.data, progress);
    std::move(neg.begin(), neg.end(), std::back_inserter(train));
    FallSplitResult r;
    r.models = train::TrainFallModels(train, c.training, &r.training, line);
    auto test = MakeFallFrames({c.test_family}, c.test_seed, c.test_scenes, c.data, progress);
    // Every stage is scored per frame, so the scenes are scored one by one, each with its own
    // room map for the map verification, and added up.
    std::size_t scored = 0;
    for (int k = 0; k < c.test_scenes; ++k) {
        const std::uint64_t seed = c.test_seed + static_cast<std::uint64_t>(k);
        const std::string prefix = fmt::format("{}-{}/", train::ToString(c.test_family), seed);
        std::vector<train::FallFrame> scene;
        for (auto& f : test)
            if (f.scene.rfind(prefix, 0) == 0) scene.push_back(std::move(f));
        scored += scene.size();
        const fall::MapVerifier map(train::LyingScene(c.test_family, seed, c.data.views).scene.Map());
        r.scores += EvaluateFall(scene, r.models, c.training.detector, &map, c.training);
    }
    PERCEPT_ENSURE(scored == test.size(), "{} of {} test frames belong to no test scene", test.size() - scored,
                   test.size());
    return r;
}

namespace {

std::string Row(const std::string& name, const BinaryCounts& c) {
    return fmt::format("| {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {} | {} | {} | {} |\n", name, c.Accuracy(),
                       c.Precision(), c.Recall(), c.F(0.5), c.tp, c.fp, c.tn, c.fn);
}

}  // namespace

std::string FallStageTable(const FallStageScores& s) {
    std::string t =
        "| stage | accuracy | precision | recall | F0.5 | TP | FP | TN | FN |\n|---|---|---|---|---|---|---|---|---|\n";
    t += Row("classifier 1 (patches)", s.classifier1);
    t += Row("classifier 2 (clusters)", s.classifier2);
    t += Row("baseline B", s.baseline);
    t += Row("single view (SV)", s.single_view);
    t += Row("SV + map verification", s.single_view_map);
    t += fmt::format("\nSingle-view misses of the {} lying people seen: no cluster of positive patches near them {}, "
                     "their cluster dropped as dense in negatives {}, rejected by classifier 2 {} (a person can "
                     "also be missed when a detection of them is counted for another).\n",
                     s.lying_seen, s.miss_no_cluster, s.miss_dense, s.miss_rejected);
    return t;
}

std::string FallSplitMarkdown(int split_number, const FallSplitConfig& c, const FallSplitResult& r) {
    const auto last = [](std::uint64_t first, int n) { return first + static_cast<std::uint64_t>(n) - 1; };
    std::string md = fmt::format(
        "## Split {}: trained on `{}` (seeds {}..{}) and `negatives` (seeds {}..{}), tested on `{}` (seeds {}..{})\n\n",
        split_number, train::ToString(c.train_family), c.first_seed, last(c.first_seed, c.scenes), c.first_seed,
        last(c.first_seed, c.scenes / 2), train::ToString(c.test_family), c.test_seed, last(c.test_seed, c.test_scenes));
    const auto& st = r.training;
    md += fmt::format("Training: {} frames, {} / {} patches (positive / negative), {} / {} clusters, baseline {} / {}; "
                      "grid search chose C = {}, gamma = {} (classifier 1) and C = {}, gamma = {} (classifier 2). "
                      "Test: {} frames, {} lying people seen.\n\n",
                      st.frames, st.patches_pos, st.patches_neg, st.clusters_pos, st.clusters_neg, st.baseline_pos,
                      st.baseline_neg, r.models.patch->c(), r.models.patch->gamma(), r.models.cluster->c(),
                      r.models.cluster->gamma(), r.scores.frames, r.scores.lying_seen);
    return md + FallStageTable(r.scores) + "\n";
}

std::string FallMeanMarkdown(const std::vector<FallStageScores>& splits) {
    std::string md = "## Mean over the two splits (F0.5)\n\n| stage |";
    for (std::size_t i = 0; i < splits.size(); ++i) md += fmt::format(" split {} |", i + 1);
    md += " mean |\n|---|";
    for (std::size_t i = 0; i <= splits.size(); ++i) md += "---|";
    md += "\n";
    auto row = [&](const std::string& name, BinaryCounts FallStageScores::*stage) {
        double sum = 0;
        md += "| " + name + " |";
        for (const auto& s : splits) {
            const double f = (s.*stage).F(0.5);
            sum += f;
            md += fmt::format(" {:.3f} |", f);
        }
        md += fmt::format(" {:.3f} |\n", splits.empty() ? 0.0 : sum / double(splits.size()));
    };
    row("classifier 1", &FallStageScores::classifier1);
    row("classifier 2", &FallStageScores::classifier2);
    row("baseline B", &FallStageScores::baseline);
    row("single view", &FallStageScores::single_view);
    row("SV + map", &FallStageScores::single_view_map);
    return md + "\n";
}

RecordingPatrolResult RunFallRecording(const std::filesystem::path& recording, const train::FallModels& models,
                                       const RecordingPatrolConfig& config,
                                       const std::function<void(const fall::ConfirmedFall&)>& on_report) {
    PERCEPT_ENSURE(config.frame_step >= 1, "the frame step must be at least 1");
    io::RecordingReader reader(recording);
    std::optional<fall::MapVerifier> map;
    if (reader.HasMap() && config.use_map) map.emplace(reader.ReadMap());
    fall::FallPipeline pipe(fall::FallDetector(config.detector, models.patch, models.cluster), std::move(map));
    std::map<std::string, std::unique_ptr<cloud::CloudGenerator>> generators;
    std::map<std::string, std::size_t> seen;  // per camera: the frame step counts each camera's frames
    PointCloud cloud;
    RecordingPatrolResult r;
    auto report = [&](const std::vector<fall::ConfirmedFall>& falls) {
        if (on_report)
            for (const auto& c : falls) on_report(c);
    };
    while (auto f = reader.Next()) {
        if (f->depth.empty() || !f->camera || !f->camera->depth) continue;
        ++r.frames_read;
        if (seen[f->camera_id]++ % static_cast<std::size_t>(config.frame_step) != 0) continue;
        ++r.frames;
        ++r.frames_per_camera[f->camera_id];
        auto& gen = generators[f->camera_id];
        if (!gen) {
            cloud::CloudConfig cc;
            cc.depth_unit_m = f->camera->depth_unit_m;
            gen = std::make_unique<cloud::CloudGenerator>(*f->camera->depth, cc);
        }
        gen->Process(f->depth, nullptr, nullptr, cloud);
        // World-frame cameras: the floor frame is the map's.
        report(pipe.Process(cloud, f->T_world_cam, Isometry3d::Identity(), f->stamp_ns).confirmed);
    }
    report(pipe.Finish());
    r.detections = pipe.detections();
    r.map_rejected = pipe.map_rejected();
    r.reports = pipe.validator().confirmed();
    return r;
}

std::string PatrolTableHeader() {
    return "| patrol | frames | detections | rejected by map | lying | reported once | more than once | false positives "
           "| detector ms/frame |\n|---|---|---|---|---|---|---|---|---|\n";
}

std::string PatrolRowMarkdown(int patrol_number, const PatrolResult& r) {
    return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.1f} |\n", patrol_number, r.frames, r.detections,
                       r.map_rejected, r.lying, r.found_once, r.found_twice, r.false_positives, r.mean_detect_ms);
}

}  // namespace percept::eval
