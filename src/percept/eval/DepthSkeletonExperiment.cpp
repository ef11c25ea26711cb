#include "percept/eval/DepthSkeletonExperiment.hpp"

#include "percept/fusion/Joints.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/core/Error.hpp"
#include "percept/core/Random.hpp"
#include "percept/detect/GroundPlane.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include "percept/pose/Lifting.hpp"
#include "percept/pose/Oracle.hpp"
#include "percept/sim/Scenario.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/track/AlphaBetaFilter.hpp"
#include "percept/train/BodyPartTraining.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

namespace percept::eval {
namespace {

struct RowAcc {
    double frame_sum = 0;
    std::size_t frames = 0, expected = 0, joints = 0;
    std::map<std::int64_t, std::pair<double, std::size_t>> person;
    std::array<double, kNumJoints> joint_sum{};
    std::array<std::size_t, kNumJoints> joint_n{};

    // One person-frame: Eq. 3.11's inner mean over the estimated joints.
    void Add(std::int64_t id, const Skeleton3D* est, const Skeleton3D& truth) {
        ++expected;
        if (!est) return;
        double sum = 0;
        std::size_t n = 0;
        for (Joint j : DepthSkeletonJoints()) {
            const Joint3D& e = (*est)[j];
            const Joint3D& t = truth[j];
            if (!e.valid || !t.valid) continue;
            const double err = (e.position - t.position).norm() * 1000.0;
            sum += err;
            ++n;
            joint_sum[static_cast<std::size_t>(Index(j))] += err;
            ++joint_n[static_cast<std::size_t>(Index(j))];
        }
        if (n == 0) return;
        frame_sum += sum / n;
        ++frames;
        joints += n;
        auto& p = person[id];
        p.first += sum / n;
        ++p.second;
    }
    RowScore Score(std::string key, std::string name) const {
        RowScore r;
        r.key = std::move(key), r.name = std::move(name);
        r.eps_mm = frames ? frame_sum / frames : std::numeric_limits<double>::quiet_NaN();
        for (const auto& [id, v] : person) r.per_person_mm[id] = v.first / v.second;
        for (int j = 0; j < kNumJoints; ++j)
            r.per_joint_mm[static_cast<std::size_t>(j)] =
                joint_n[static_cast<std::size_t>(j)] ? joint_sum[static_cast<std::size_t>(j)] / joint_n[static_cast<std::size_t>(j)]
                                                      : std::numeric_limits<double>::quiet_NaN();
        r.per_joint_n = joint_n;
        r.frames = frames;
        r.expected = expected;
        r.coverage = expected ? double(joints) / double(expected * DepthSkeletonJoints().size()) : 0.0;
        return r;
    }
};

// The per-joint mean of several skeletons (valid joints only).
Skeleton3D Average(const std::vector<Skeleton3D>& ss) {
    Skeleton3D out;
    for (int j = 0; j < kNumJoints; ++j) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
        for (const auto& s : ss)
            if (s.joints[static_cast<std::size_t>(j)].valid) sum += s.joints[static_cast<std::size_t>(j)].position, ++n;
        if (n) {
            out.joints[static_cast<std::size_t>(j)].position = sum / n;
            out.joints[static_cast<std::size_t>(j)].valid = true;
        }
    }
    return out;
}

bool IsHand(int j) { return j == Index(Joint::kLeftWrist) || j == Index(Joint::kRightWrist); }

struct AlphaBetaSkeleton {
    std::array<std::optional<track::AlphaBetaFilter>, kNumJoints> joints;
    double last_t = -1;
};

}  // namespace

const std::vector<Joint>& DepthSkeletonJoints() {
    static const std::vector<Joint> kJoints = {
        Joint::kNose,      Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftElbow, Joint::kRightElbow,
        Joint::kLeftWrist, Joint::kRightWrist,   Joint::kLeftHip,       Joint::kRightHip,  Joint::kLeftKnee,
        Joint::kRightKnee, Joint::kLeftAnkle,    Joint::kRightAnkle};
    return kJoints;
}

const RowScore* DepthSkeletonEvalResult::Row(const std::string& key) const {
    for (const auto& r : rows)
        if (r.key == key) return &r;
    return nullptr;
}

DepthSkeletonEvalResult RunDepthSkeletonEval(const DepthSkeletonEvalConfig& c, std::shared_ptr<const fusion::BodyPartForest> forest,
                                             const std::function<void(const std::string&)>& log) {
    sim::Scenario scenario = sim::LoadScenario(c.scenario);
    if (c.duration_s > 0) scenario.duration_s = std::min(scenario.duration_s, c.duration_s);
    if (c.cameras > 0 && static_cast<std::size_t>(c.cameras) < scenario.cameras.size()) scenario.cameras.resize(static_cast<std::size_t>(c.cameras));
    const sim::Simulator sim(scenario);
    const fusion::DepthSkeletonEstimator estimator(forest, c.skeleton);
    fusion::DepthSkeletonConfig no_icp_config = c.skeleton;
    no_icp_config.icp_enabled = false;
    const fusion::DepthSkeletonEstimator no_icp(forest, no_icp_config);
    const std::size_t ncam = sim.network().cameras.size();
    DepthSkeletonEvalResult res;
    res.scenario = scenario.name;
    if (c.calibration_error_m > 0 || c.calibration_error_deg > 0)
        res.scenario += fmt::format(", calibration off by {:.0f} cm and {:.1f}° per camera", 100 * c.calibration_error_m,
                                    c.calibration_error_deg);
    res.cameras = static_cast<int>(ncam);

    std::vector<cloud::CloudGenerator> clouds;
    std::vector<detect::PeopleDetector> detectors;
    detect::PeopleDetectorConfig dc;
    dc.person_mask = true;
    for (const auto& cam : sim.network().cameras) {
        cloud::CloudConfig cc;
        cc.depth_unit_m = cam.depth_unit_m;
        clouds.emplace_back(*cam.depth, cc);
        detectors.emplace_back(*cam.depth, dc);
    }
    pose::OracleEstimator oracle;
    RowAcc acc_a, acc_b, acc_c, acc_d, acc_e, acc_e0, acc_f, acc_g;
    // The calibration error of each camera (world-side: T_err * T_world_cam).
    std::vector<Isometry3d> T_err(ncam, Isometry3d::Identity());
    Rng err_rng(SubSeed(scenario.seed, 0xca1b));
    for (auto& T : T_err) {
        const auto unit = [&] {
            Eigen::Vector3d v(err_rng.Gaussian(), err_rng.Gaussian(), err_rng.Gaussian());
            return Eigen::Vector3d(v.normalized());
        };
        T.linear() = Eigen::AngleAxisd(c.calibration_error_deg * M_PI / 180, unit()).toRotationMatrix();
        T.translation() = c.calibration_error_m * unit();
    }
    std::map<std::pair<std::size_t, std::int64_t>, AlphaBetaSkeleton> ab;  // (camera, person)
    std::map<std::int64_t, fusion::FacingMemory> facing_memory;  // per person: the facing hints
    fusion::FacingMemoryConfig facing_config;
    facing_config.max_gap_s = std::max(facing_config.max_gap_s, 1.5 * c.step_s);
    std::vector<double> fused_ms;
    PointCloud pc;
    for (double t = 0.5 * c.step_s; t < scenario.duration_s; t += c.step_s) {
        ++res.instants;
        const auto frames = train::RenderInstant(sim, t);
        const GroundTruthFrame truth = sim.TruthAt(t);
        std::vector<const PersonTruth*> standing;
        for (const auto& p : truth.people)
            if (!p.fallen) standing.push_back(&p);
        res.truth_person_frames += standing.size();
        // Per camera: detect, cut each person's points out, match them to the truth.
        struct Seen {
            std::size_t camera;
            fusion::PersonView view;
            std::array<int, 4> box;
            std::vector<std::uint8_t> parts;  // the true part of each point (row g)
        };
        std::map<std::int64_t, std::vector<Seen>> seen;
        for (std::size_t k = 0; k < ncam; ++k) {
            const sim::SimFrame& f = frames[k];
            const Intrinsics& K = *f.frame.camera->depth;
            clouds[k].Process(f.frame.depth, nullptr, nullptr, pc);
            const auto det = detectors[k].Detect(pc, nullptr, detect::Plane::FromCalibration(f.frame.T_world_cam));
            if (det.mask.empty()) continue;
            // Every detected person's points, true parts and box, in one pass over the mask.
            std::vector<Seen> cut(det.people.size(), Seen{k, {}, {K.width(), K.height(), -1, -1}, {}});
            for (int y = 0; y < pc.height(); ++y)
                for (int x = 0; x < pc.width(); ++x) {
                    const std::size_t i = static_cast<std::size_t>(y) * pc.width() + x;
                    const std::size_t l = det.mask.data()[i];
                    if (l == 0 || l > cut.size()) continue;
                    Seen& s = cut[l - 1];
                    s.view.points_cam.push_back(pc.Point(i));
                    s.parts.push_back(f.truth.parts.empty() ? 0 : f.truth.parts.data()[i]);
                    s.box = {std::min(s.box[0], x), std::min(s.box[1], y), std::max(s.box[2], x), std::max(s.box[3], y)};
                }
            for (std::size_t p = 0; p < det.people.size(); ++p) {
                Seen& s = cut[p];
                s.view.camera_id = f.frame.camera_id;
                s.view.T_world_cam = T_err[k] * f.frame.T_world_cam;
                s.view.intrinsics = K;
                const Eigen::Vector3d centroid = f.frame.T_world_cam * det.people[p].centroid_cam;
                const PersonTruth* best = nullptr;
                double bd = c.match_m;
                for (const PersonTruth* g : standing) {
                    const auto m = g->skeleton.MeanPosition({Joint::kLeftHip, Joint::kRightHip, Joint::kChest});
                    if (!m) continue;
                    const double d = (m->head<2>() - centroid.head<2>()).norm();
                    if (d < bd) bd = d, best = g;
                }
                if (best) seen[best->id].push_back(std::move(s));
            }
        }
        for (const PersonTruth* g : standing) {
            const auto it = seen.find(g->id);
            const std::vector<Seen>* views = it == seen.end() ? nullptr : &it->second;
            if (views) ++res.detected_person_frames;
            // Facing hints: the velocity of the person's legs over the previous instants, the
            // previous facing (as a camera node keeps them, fusion::AdvanceFacing).
            fusion::FacingHints hints;
            if (views) {
                std::vector<Eigen::Vector3f> world;
                for (const auto& s : *views)
                    for (const auto& p : s.view.points_cam) world.push_back((s.view.T_world_cam * p.cast<double>()).cast<float>());
                if (const auto centre = fusion::MotionCentre(world, Isometry3d::Identity()))
                    hints = fusion::AdvanceFacing(facing_memory[g->id], *centre, t, facing_config);
            }
            const Eigen::Vector2d true_facing = train::TruthFacing(g->skeleton);

            // (e) fused, and the facing it chose.
            if (views) {
                std::vector<fusion::PersonView> pv;
                for (const auto& s : *views) pv.push_back(s.view);
                const auto t0 = std::chrono::steady_clock::now();
                const auto r = estimator.EstimateFused(pv, hints);
                fused_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                ++res.statuses[std::string(fusion::ToString(r.status))];
                res.icp_accepted += static_cast<std::size_t>(r.icp_accepted);
                res.facing_refined += r.facing_refined;
                res.icp_refused += static_cast<std::size_t>(r.icp_refused);
                for (const auto& i : r.icp) ++res.icp_statuses[std::string(fusion::ToString(i.status))];
                if (r.status != fusion::DepthSkeletonStatus::kNoPoints && r.status != fusion::DepthSkeletonStatus::kNoFrontalView) {
                    auto& f = res.facing[std::string(fusion::ToString(r.frontal.cue))];
                    f.first += r.frontal.facing.dot(true_facing) > 0;
                    ++f.second;
                    fusion::RememberFacing(facing_memory[g->id], r.frontal);
                }
                acc_e.Add(g->id, r.ok() ? &r.skeleton : nullptr, g->skeleton);
                if (r.status != fusion::DepthSkeletonStatus::kNoPoints && r.status != fusion::DepthSkeletonStatus::kNoFrontalView &&
                    r.status != fusion::DepthSkeletonStatus::kNotOnePerson) {
                    // (g): the same virtual view with the true part labels instead of the forest's.
                    std::vector<Eigen::Vector3f> world;
                    std::vector<std::uint8_t> parts;
                    for (const auto& sv : *views)
                        for (std::size_t i = 0; i < sv.view.points_cam.size(); ++i) {
                            world.push_back((sv.view.T_world_cam * sv.view.points_cam[i].cast<double>()).cast<float>());
                            parts.push_back(sv.parts[i]);
                        }
                    fusion::VirtualImage img;
                    fusion::RenderDepth(world, parts, r.intrinsics, r.T_world_image.inverse(), estimator.config().view, img);
                    const Skeleton3D sg = fusion::EstimateJoints(img.depth, img.labels, nullptr, r.intrinsics, r.T_world_image,
                                                                 forest->far_m(), estimator.config().joints);
                    acc_g.Add(g->id, sg.CountValid() >= c.skeleton.min_joints ? &sg : nullptr, g->skeleton);
                } else {
                    acc_g.Add(g->id, nullptr, g->skeleton);
                }
                if (c.compare_icp) {
                    const auto r0 = no_icp.EstimateFused(pv, hints);
                    acc_e0.Add(g->id, r0.ok() ? &r0.skeleton : nullptr, g->skeleton);
                }
            } else {
                acc_e.Add(g->id, nullptr, g->skeleton);
                acc_g.Add(g->id, nullptr, g->skeleton);
                if (c.compare_icp) acc_e0.Add(g->id, nullptr, g->skeleton);
            }
            if (!c.rows_single) continue;
            // (b), (c), (d), (a), (f) per camera that saw the person.
            std::vector<Skeleton3D> singles, lifted;
            for (std::size_t k = 0; k < ncam; ++k) {
                const Seen* s = nullptr;
                if (views)
                    for (const auto& v : *views)
                        if (v.camera == k) s = &v;
                // Every camera that could see the person is asked (the truth's visible pixels).
                bool visible = false;
                for (const auto& pp : frames[k].truth.people)
                    if (pp.id == g->id && pp.pixels >= 500) visible = true;
                if (!visible && !s) continue;
                const auto rb = s ? std::optional(estimator.EstimateSingle(s->view, hints)) : std::nullopt;
                const bool ok = rb && rb->ok();
                if (ok) singles.push_back(rb->skeleton);
                if (ok && rb->flipped) ++res.flipped_single;
                acc_b.Add(g->id, ok ? &rb->skeleton : nullptr, g->skeleton);
                // (c) alpha-beta on (b), per camera and person.
                if (ok) {
                    AlphaBetaSkeleton& f = ab[{k, g->id}];
                    Skeleton3D sm = rb->skeleton;
                    const double dt = f.last_t >= 0 ? t - f.last_t : 0;
                    const bool fresh = f.last_t < 0 || dt > 1.5 * c.step_s;
                    for (int j = 0; j < kNumJoints; ++j) {
                        auto& jf = f.joints[static_cast<std::size_t>(j)];
                        const Joint3D& m = rb->skeleton.joints[static_cast<std::size_t>(j)];
                        if (!m.valid) continue;
                        const double a = IsHand(j) ? c.hand_alpha : c.alpha, b = IsHand(j) ? c.hand_beta : c.beta;
                        if (fresh || !jf) jf.emplace(m.position, a, b);
                        else jf->Update(m.position, dt);
                        sm.joints[static_cast<std::size_t>(j)].position = jf->position();
                    }
                    f.last_t = t;
                    acc_c.Add(g->id, &sm, g->skeleton);
                } else {
                    acc_c.Add(g->id, nullptr, g->skeleton);
                }
                // (a) the whole depth image, joints from the person's window.
                if (c.row_whole) {
                    if (s) {
                        const sim::SimFrame& f = frames[k];
                        DepthImageF depth(f.frame.depth.width(), f.frame.depth.height());
                        for (std::size_t i = 0; i < depth.size(); ++i)
                            depth.data()[i] = f.frame.depth.data()[i] * static_cast<float>(f.frame.camera->depth_unit_m);
                        const int mx = (s->box[2] - s->box[0]) / 8, my = (s->box[3] - s->box[1]) / 8;
                        const auto ra = estimator.EstimateWholeImage(depth, *f.frame.camera->depth, f.frame.T_world_cam,
                                                                     {s->box[0] - mx, s->box[1] - my, s->box[2] + mx, s->box[3] + my}, hints);
                        acc_a.Add(g->id, ra.ok() ? &ra.skeleton : nullptr, g->skeleton);
                    } else {
                        acc_a.Add(g->id, nullptr, g->skeleton);
                    }
                }
                // (f) the oracle's 2D joints lifted with the median depth.
                if (c.row_oracle) {
                    const sim::SimFrame& f = frames[k];
                    const auto people2d = oracle.Detect(f.truth, f.frame.depth.width(), f.frame.depth.height());
                    for (const auto& s2 : people2d)
                        if (s2.id == g->id) {
                            Skeleton3D cam = pose::LiftSkeleton(s2, f.frame.depth.View(), *f.frame.camera->depth);
                            if (cam.CountValid() > 0) lifted.push_back(cam.Transformed(f.frame.T_world_cam));
                        }
                }
            }
            if (!singles.empty()) {
                const Skeleton3D avg = Average(singles);
                acc_d.Add(g->id, &avg, g->skeleton);
            } else {
                acc_d.Add(g->id, nullptr, g->skeleton);
            }
            if (c.row_oracle) {
                if (!lifted.empty()) {
                    const Skeleton3D avg = Average(lifted);
                    acc_f.Add(g->id, &avg, g->skeleton);
                } else {
                    acc_f.Add(g->id, nullptr, g->skeleton);
                }
            }
        }
        if (log && res.instants % 20 == 0) log(fmt::format("{}: {:.1f} s of {:.1f}", scenario.name, t, scenario.duration_s));
    }
    if (c.row_whole && c.rows_single) res.rows.push_back(acc_a.Score("a", "forest on the whole depth image (no people detection)"));
    if (c.rows_single) {
        res.rows.push_back(acc_b.Score("b", "single view with people detection"));
        res.rows.push_back(acc_c.Score("c", "single view with people detection and alpha-beta"));
        res.rows.push_back(acc_d.Score("d", "multi-view at the skeleton level (average of single views)"));
    }
    res.rows.push_back(acc_e.Score("e", "multi-view at the depth level (fusion, frontal view)"));
    if (c.compare_icp) res.rows.push_back(acc_e0.Score("e0", "(e) without ICP"));
    if (c.row_oracle && c.rows_single) res.rows.push_back(acc_f.Score("f", "RGB reference: 2D oracle lifted, averaged over views"));
    if (c.rows_single) res.rows.push_back(acc_g.Score("g", "(e) with the true part labels: what the joint step alone loses"));
    if (!fused_ms.empty()) {
        double s = 0;
        for (double v : fused_ms) s += v;
        res.fused_ms_mean = s / fused_ms.size();
        std::sort(fused_ms.begin(), fused_ms.end());
        res.fused_ms_p95 = fused_ms[std::min(fused_ms.size() - 1, static_cast<std::size_t>(0.95 * fused_ms.size()))];
    }
    return res;
}

std::string DepthSkeletonMarkdown(const std::vector<DepthSkeletonEvalResult>& results, const std::string& command) {
    std::string md =
        "# Results: the depth-only multi-view skeleton\n\nMade by `" + command +
        "` (docs/skeleton-depth.md). ε is Eq. 3.11 of the seed thesis: the mean over person-frames of the mean error of "
        "the joints a method estimated (nose, shoulders, elbows, wrists, hips, knees, ankles), in mm, against the "
        "simulator's truth; coverage is the share of those joints it estimated, over every person-frame a standing person "
        "was in view. All on the simulator: no labelled real depth skeletons exist here (the real depth frames are "
        "labelled, not scored: docs/skeleton-depth.md shows them).\n\n";
    for (const auto& r : results) {
        md += fmt::format("## {} ({} cameras)\n\n{} instants, {} standing person-frames, {} detected by at least one camera; "
                          "fused path: ICP accepted {} / refused {}, {} frames labelled again at their own joints' facing; "
                          "{} single views flipped (back to the camera); "
                          "EstimateFused {:.1f} ms per person mean, {:.1f} ms p95 (one core).\n\n",
                          r.scenario, r.cameras, r.instants, r.truth_person_frames, r.detected_person_frames, r.icp_accepted,
                          r.icp_refused, r.facing_refined, r.flipped_single, r.fused_ms_mean, r.fused_ms_p95);
        md += "| row | method | ε (mm) | coverage | person-frames | per person ε (mm) |\n|---|---|---|---|---|---|\n";
        for (const auto& row : r.rows) {
            std::string pp;
            for (const auto& [id, v] : row.per_person_mm) pp += fmt::format("{}{}: {:.0f}", pp.empty() ? "" : ", ", id, v);
            md += fmt::format("| ({}) | {} | {:.1f} | {:.0f} % | {} / {} | {} |\n", row.key, row.name, row.eps_mm,
                              100 * row.coverage, row.frames, row.expected, pp);
        }
        md += "\nPer joint (mm):\n\n| joint |";
        for (const auto& row : r.rows) md += fmt::format(" ({}) |", row.key);
        md += "\n|---|";
        for (std::size_t i = 0; i < r.rows.size(); ++i) md += "---|";
        md += "\n";
        for (Joint j : DepthSkeletonJoints()) {
            md += fmt::format("| {} |", JointName(j));
            for (const auto& row : r.rows) {
                const double v = row.per_joint_mm[static_cast<std::size_t>(Index(j))];
                md += std::isfinite(v) ? fmt::format(" {:.0f} |", v) : " – |";
            }
            md += "\n";
        }
        md += "\nFacing (front or back) on the fused path, by the cue that decided it:\n\n| cue | right | of |\n|---|---|---|\n";
        for (const auto& [cue, v] : r.facing) md += fmt::format("| {} | {} | {} |\n", cue, v.first, v.second);
        md += "\nFused-path outcomes: ";
        std::string st;
        for (const auto& [k, v] : r.statuses) st += fmt::format("{}{} {}", st.empty() ? "" : ", ", k, v);
        md += st + ".";
        std::string icp;
        for (const auto& [k, v] : r.icp_statuses) icp += fmt::format("{}{} {}", icp.empty() ? "" : ", ", k, v);
        if (!icp.empty()) md += " ICP: " + icp + ".";
        md += "\n\n";
    }
    md += "The seed's Table 3.1 (two Kinect v1, two people, manually annotated truth), ε in mm: [12] 97.82 / 139.50; "
          "single view with PD 34.35 / 35.01; with PD and JT 34.50 / 35.35; multi-view at the skeleton level 30.50 / "
          "29.65; multi-view at the depth level 23.26 / 28.22: (e) 20–33 % better than (b), 5–24 % better than (d).\n\n";
    md += "How much better (e) is than (b) and (d) here (1 − ε_e / ε_row):\n\n| scenario | cameras | (e) vs (b) | (e) vs (d) |\n|---|---|---|---|\n";
    for (const auto& r : results) {
        const RowScore *b = nullptr, *d = nullptr, *e = nullptr;
        for (const auto& row : r.rows) {
            if (row.key == "b") b = &row;
            if (row.key == "d") d = &row;
            if (row.key == "e") e = &row;
        }
        if (!b || !d || !e) continue;
        md += fmt::format("| {} | {} | {:.1f} % | {:.1f} % |\n", r.scenario, r.cameras, 100 * (1 - e->eps_mm / b->eps_mm),
                          100 * (1 - e->eps_mm / d->eps_mm));
    }
    return md;
}

}  // namespace percept::eval
