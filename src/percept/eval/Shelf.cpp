#include "percept/eval/Shelf.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"
#include "percept/io/CalibrationFormats.hpp"
#include "percept/pipeline/Master.hpp"
#include "percept/track/Hungarian.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>

namespace percept::eval {
namespace {

namespace fs = std::filesystem;

// Whitespace-separated numbers with the file and the item being read in every error.
class Numbers {
public:
    explicit Numbers(const fs::path& file) : file_(file.string()) {
        RequireRegularFile(file, "Shelf data file");
        in_.open(file);
        if (!in_) PERCEPT_THROW("cannot open {}", file_);
    }
    double Next(const std::string& what) {
        double v;
        if (!(in_ >> v)) PERCEPT_THROW("{}: expected a number ({}) after {} numbers", file_, what, read_);
        if (!std::isfinite(v)) PERCEPT_THROW("{}: {} is not finite (number {})", file_, what, read_);
        ++read_;
        return v;
    }
    int Count(const std::string& what, int max) {
        const double v = Next(what);
        if (v < 0 || v > max || v != std::floor(v))
            PERCEPT_THROW("{}: {} must be a whole number in [0, {}], not {} (number {})", file_, what, max, v, read_);
        return static_cast<int>(v);
    }
    void ExpectEnd() {
        std::string rest;
        if (in_ >> rest) PERCEPT_THROW("{}: unexpected data after the last frame ('{}')", file_, rest);
    }

private:
    std::string file_;
    std::ifstream in_;
    std::size_t read_ = 0;
};

// The 26 limbs in the order the files list their score matrices (not OpenPose's network order).
constexpr std::array<std::array<int, 2>, 26> kFileLimbs = {{{1, 8}, {9, 10}, {10, 11}, {8, 9}, {8, 12}, {12, 13},
                                                            {13, 14}, {1, 2}, {2, 3}, {3, 4}, {2, 17}, {1, 5},
                                                            {5, 6}, {6, 7}, {5, 18}, {1, 0}, {0, 15}, {0, 16},
                                                            {15, 17}, {16, 18}, {14, 19}, {19, 20}, {14, 21},
                                                            {11, 22}, {22, 23}, {11, 24}}};
constexpr int kMaxCandidates = 1000;

std::vector<pose::PartCandidates> ReadDetections(const fs::path& file, const Intrinsics& k) {
    const pose::OpenPoseLayout& layout = pose::Body25Layout();
    std::array<int, 26> to_layout{};
    for (std::size_t f = 0; f < kFileLimbs.size(); ++f) {
        to_layout[f] = -1;
        for (std::size_t l = 0; l < layout.limbs.size(); ++l)
            if (layout.limbs[l] == kFileLimbs[f]) to_layout[f] = static_cast<int>(l);
        PERCEPT_ENSURE(to_layout[f] >= 0, "BODY_25 has no limb {}-{}", kFileLimbs[f][0], kFileLimbs[f][1]);
    }
    Numbers in(file);
    const int type = in.Count("the skeleton type", 100);
    if (type != 4) PERCEPT_THROW("{}: skeleton type {} is not BODY_25 (4)", file.string(), type);
    const int frames = in.Count("the frame count", 1000000);
    std::vector<pose::PartCandidates> out(static_cast<std::size_t>(frames));
    for (auto& frame : out) {
        frame.parts.resize(static_cast<std::size_t>(layout.num_parts));
        for (auto& part : frame.parts) {
            const int n = in.Count("a candidate count", kMaxCandidates);
            part.resize(static_cast<std::size_t>(n));
            for (auto& c : part) c.pixel.x() = in.Next("x") * (k.width() - 1);
            for (auto& c : part) c.pixel.y() = in.Next("y") * (k.height() - 1);
            for (auto& c : part) c.score = static_cast<float>(in.Next("a candidate score"));
        }
        frame.limb_scores.resize(layout.limbs.size());
        for (std::size_t f = 0; f < kFileLimbs.size(); ++f) {
            const std::size_t na = frame.parts[kFileLimbs[f][0]].size(), nb = frame.parts[kFileLimbs[f][1]].size();
            auto& m = frame.limb_scores[static_cast<std::size_t>(to_layout[f])];
            m.resize(na * nb);
            for (auto& v : m) v = static_cast<float>(in.Next("a limb score"));
        }
    }
    in.ExpectEnd();
    return out;
}

std::vector<std::vector<ShelfPerson>> ReadTruth(const fs::path& file) {
    Numbers in(file);
    const int joints = in.Count("the joint count", 100);
    if (joints != kShelfJoints) PERCEPT_THROW("{}: {} joints, the Shelf truth has {}", file.string(), joints, kShelfJoints);
    const int frames = in.Count("the frame count", 1000000);
    std::vector<std::vector<ShelfPerson>> out(static_cast<std::size_t>(frames));
    for (auto& frame : out) {
        frame.resize(static_cast<std::size_t>(in.Count("a person count", 100)));
        for (auto& p : frame) {
            p.id = in.Count("a person id", 1000);
            for (int row = 0; row < 4; ++row)
                for (int j = 0; j < kShelfJoints; ++j) {
                    const double v = in.Next("a joint value");
                    if (row < 3) p.joints[j][row] = v;
                    else p.valid[j] = v != 0;
                }
        }
    }
    in.ExpectEnd();
    return out;
}

// Mean distance over the joints both have; infinity with fewer than 3.
double MeanJointDistance(const ShelfPerson& p, const std::array<std::optional<Eigen::Vector3d>, kShelfJoints>& e) {
    double sum = 0;
    int n = 0;
    for (int j = 0; j < kShelfJoints; ++j)
        if (p.valid[j] && e[j]) sum += (*e[j] - p.joints[j]).norm(), ++n;
    return n >= 3 ? sum / n : std::numeric_limits<double>::infinity();
}

// PCP's test of one limb: the mean endpoint error under half the true limb length.
bool LimbCorrect(const ShelfPerson& p, const std::array<std::optional<Eigen::Vector3d>, kShelfJoints>& e,
                 const ShelfLimb& limb) {
    const auto& ea = e[limb.a];
    const auto& eb = e[limb.b];
    if (!ea || !eb) return false;
    const double len = (p.joints[limb.a] - p.joints[limb.b]).norm();
    return (*ea - p.joints[limb.a]).norm() + (*eb - p.joints[limb.b]).norm() < len;
}

// 4D Association's scoring of one frame (see ShelfResult::four_d_protocol).
void ScoreFourDProtocol(const std::vector<ShelfPerson>& truth, const std::vector<Skeleton3D>& estimates,
                        ShelfPcpTally& tally) {
    std::vector<std::array<std::optional<Eigen::Vector3d>, kShelfJoints>> est;
    for (const auto& s : estimates) est.push_back(ShelfJointsFromSkeleton(s, ShelfHeadRule::kFourDAssociation));
    std::vector<const ShelfPerson*> actors;
    for (const ShelfPerson& p : truth)
        if (p.id >= 0 && p.id < 3) actors.push_back(&p);
    if (actors.empty() || est.empty()) return;
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(actors.size()), static_cast<Eigen::Index>(est.size()));
    for (std::size_t i = 0; i < actors.size(); ++i)
        for (std::size_t k = 0; k < est.size(); ++k)
            cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = MeanJointDistance(*actors[i], est[k]);
    for (const auto& [i, k] : track::AssignWithGate(cost, std::numeric_limits<double>::max())) {
        const ShelfPerson& p = *actors[static_cast<std::size_t>(i)];
        const auto a = static_cast<std::size_t>(p.id);
        for (const ShelfLimb& limb : ShelfLimbs()) {
            if (!p.valid[limb.a] || !p.valid[limb.b]) continue;
            ++tally.total[a];
            if (LimbCorrect(p, est[static_cast<std::size_t>(k)], limb)) ++tally.correct[a];
        }
    }
}

}  // namespace

ShelfData LoadShelf(const std::filesystem::path& dir) {
    if (!fs::is_directory(dir))
        PERCEPT_THROW("{} is not a folder (give the Shelf data folder with calibration.json, detection/ and gt.txt)",
                      dir.string());
    ShelfData d;
    d.network = io::ReadShelfCalibration(dir / "calibration.json");
    std::size_t frames = std::numeric_limits<std::size_t>::max();
    std::vector<std::vector<pose::PartCandidates>> per_camera;
    for (const CameraInfo& cam : d.network.cameras) {
        per_camera.push_back(ReadDetections(dir / "detection" / (cam.id + ".txt"), *cam.color));
        frames = std::min(frames, per_camera.back().size());
    }
    d.truth = ReadTruth(dir / "gt.txt");
    if (d.truth.size() != frames)
        PERCEPT_THROW("{}: {} frames of truth for {} frames of detections", (dir / "gt.txt").string(), d.truth.size(),
                      frames);
    for (const auto& c : per_camera)
        if (c.size() != frames) PERCEPT_THROW("{}: the cameras' detection files differ in frame count", dir.string());
    d.detections.assign(frames, {});
    for (std::size_t f = 0; f < frames; ++f)
        for (auto& c : per_camera) d.detections[f].push_back(std::move(c[f]));
    return d;
}

std::array<std::optional<Eigen::Vector3d>, kShelfJoints> ShelfJointsFromSkeleton(const Skeleton3D& s,
                                                                                  ShelfHeadRule rule) {
    std::array<std::optional<Eigen::Vector3d>, kShelfJoints> out;
    auto get = [&](Joint j) -> std::optional<Eigen::Vector3d> {
        return s[j].valid ? std::optional(s[j].position) : std::nullopt;
    };
    const Joint order[12] = {Joint::kRightAnkle,   Joint::kRightKnee,    Joint::kRightHip,   Joint::kLeftHip,
                             Joint::kLeftKnee,     Joint::kLeftAnkle,    Joint::kRightWrist, Joint::kRightElbow,
                             Joint::kRightShoulder, Joint::kLeftShoulder, Joint::kLeftElbow,  Joint::kLeftWrist};
    for (int i = 0; i < 12; ++i) out[static_cast<std::size_t>(i)] = get(order[i]);
    auto mid = [&](Joint a, Joint b) -> std::optional<Eigen::Vector3d> {
        const auto pa = get(a), pb = get(b);
        return pa && pb ? std::optional<Eigen::Vector3d>(0.5 * (*pa + *pb)) : std::nullopt;
    };
    const auto chest = mid(Joint::kLeftShoulder, Joint::kRightShoulder);
    auto head = mid(Joint::kLeftEar, Joint::kRightEar);
    if (!head) head = mid(Joint::kLeftEye, Joint::kRightEye);
    out[14] = mid(Joint::kLeftHip, Joint::kRightHip);
    if (!chest || !head) return out;
    const Eigen::Vector3d up = *head - *chest;
    out[12] = *chest + 0.5 * up;
    if (rule == ShelfHeadRule::kEars) {
        out[13] = *head + 0.5 * up;
    } else if (out[14]) {
        const Eigen::Vector3d facing =
            (*chest - *out[14]).cross(*get(Joint::kRightShoulder) - *get(Joint::kLeftShoulder));
        if (facing.norm() > 1e-9) out[13] = *out[12] + 0.125 * facing.normalized() + Eigen::Vector3d(0, 0, 0.145);
    }
    return out;
}

const std::array<ShelfLimb, 10>& ShelfLimbs() {
    static const std::array<ShelfLimb, 10> limbs = {{{9, 10, "left upper arm"},
                                                     {8, 7, "right upper arm"},
                                                     {10, 11, "left lower arm"},
                                                     {7, 6, "right lower arm"},
                                                     {3, 4, "left upper leg"},
                                                     {2, 1, "right upper leg"},
                                                     {4, 5, "left lower leg"},
                                                     {1, 0, "right lower leg"},
                                                     {12, 13, "head"},
                                                     {12, 14, "torso"}}};
    return limbs;
}

ShelfResult RunShelf(const ShelfData& data, const ShelfConfig& config,
                     const std::function<void(const std::string&)>& progress) {
    using Clock = std::chrono::steady_clock;
    PERCEPT_ENSURE(config.scored == "tracks" || config.scored == "triangulated",
                   "the scored estimate must be 'tracks' or 'triangulated', not '{}'", config.scored);
    PERCEPT_ENSURE(config.rate_hz > 0, "the Shelf frame rate must be positive");
    const std::size_t first = std::min(config.first_frame, data.detections.size());
    const std::size_t end = config.frame_count ? std::min(data.detections.size(), first + config.frame_count)
                                               : data.detections.size();
    ShelfResult r;
    pipeline::PipelineConfig pc = config.pipeline;
    pc.people_detection = false;
    pipeline::Master master(data.network, pc);
    MotAccumulator mot(EvalConfig{});
    auto stamp_of = [&](std::size_t f) { return static_cast<Stamp>(std::llround(double(f) * 1e9 / config.rate_hz)); };

    auto score = [&](std::size_t f, const std::vector<Skeleton3D>& estimates, const std::vector<std::int64_t>& ids) {
        std::vector<std::array<std::optional<Eigen::Vector3d>, kShelfJoints>> est;
        for (const auto& s : estimates) est.push_back(ShelfJointsFromSkeleton(s));
        const auto& truth = data.truth[f];
        r.estimates += est.size();
        r.truth_people += truth.size();
        std::vector<std::int64_t> person_ids;
        std::vector<bool> care;
        for (const ShelfPerson& p : truth) {
            person_ids.push_back(p.id);
            care.push_back(p.id >= 0 && p.id < 3);
        }
        mot.Add(stamp_of(f), person_ids, care, ids, [&](std::size_t i, std::size_t k) {
            const auto& pel = est[k][14];
            return pel && truth[i].valid[14] ? (*pel - truth[i].joints[14]).norm()
                                             : std::numeric_limits<double>::infinity();
        });
        for (const ShelfPerson& p : truth) {
            if (p.id < 0 || p.id >= 3) continue;
            const auto a = static_cast<std::size_t>(p.id);
            ++r.person_frames[a];
            int best = -1;
            double best_d = std::numeric_limits<double>::infinity();
            for (std::size_t k = 0; k < est.size(); ++k)
                if (const double d = MeanJointDistance(p, est[k]); d < best_d) best_d = d, best = static_cast<int>(k);
            if (best < 0) ++r.person_missed[a];
            for (std::size_t l = 0; l < ShelfLimbs().size(); ++l) {
                const ShelfLimb& limb = ShelfLimbs()[l];
                if (!p.valid[limb.a] || !p.valid[limb.b]) continue;
                ++r.pcp.total[a];
                ++r.limb_total_by_type[a][l];
                if (best >= 0 && LimbCorrect(p, est[static_cast<std::size_t>(best)], limb)) {
                    ++r.pcp.correct[a];
                    ++r.limb_correct_by_type[a][l];
                }
            }
            if (best < 0) continue;
            for (int j = 0; j < kShelfJoints; ++j)
                if (p.valid[j] && est[static_cast<std::size_t>(best)][j]) {
                    const double e = (*est[static_cast<std::size_t>(best)][j] - p.joints[j]).norm();
                    r.mpjpe_m.Add(e);
                    r.joint_error_m[static_cast<std::size_t>(j)].Add(e);
                }
        }
        ScoreFourDProtocol(truth, estimates, r.four_d_protocol);
        ++r.frames;
    };

    // Each frame's five views go through the master, which is then flushed (the reorder buffer
    // would hold the frame back); by then its instant is triangulated and tracked.
    for (std::size_t f = first; f < end; ++f) {
        if (progress && (f - first) % 50 == 0) progress(fmt::format("frame {} of {}", f - first, end - first));
        std::vector<NodeOutput> outs;
        const auto t0 = Clock::now();
        for (std::size_t c = 0; c < data.network.cameras.size(); ++c) {
            NodeOutput o;
            o.camera_id = data.network.cameras[c].id;
            o.stamp_ns = stamp_of(f);
            o.frame_index = static_cast<std::int64_t>(f);
            o.T_world_cam = data.network.cameras[c].T_world_cam;
            o.skeletons_2d = pose::AssembleOpenPose(data.detections[f][c], pose::Body25Layout(), config.grouping);
            outs.push_back(std::move(o));
        }
        const auto t1 = Clock::now();
        for (auto& o : outs) master.Push(std::move(o));
        master.Finish();
        const auto t2 = Clock::now();
        std::vector<Skeleton3D> est;
        std::vector<std::int64_t> ids;
        if (config.scored == "triangulated") {
            est = master.last_triangulated();
            for (std::size_t i = 0; i < est.size(); ++i) ids.push_back(static_cast<std::int64_t>(1000000 + i));
        } else {
            for (const Track& t : master.Tracks())
                if (t.skeleton) est.push_back(*t.skeleton), ids.push_back(t.id);
        }
        score(f, est, ids);
        if (config.on_frame) config.on_frame(f, est, ids);
        r.seconds_grouping += std::chrono::duration<double>(t1 - t0).count();
        r.seconds_master += std::chrono::duration<double>(t2 - t1).count();
    }
    r.mot = mot.mot();
    r.master = master.stats();
    r.tracker = master.tracker().stats();
    return r;
}

int DetectorBehaviourJoint(int k) {
    static constexpr int kCoco[12] = {5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
    return kCoco[k];
}

namespace {
// The Shelf truth joint of each of the 12 body joints (COCO 5..16 order: l/r shoulder, l/r
// elbow, l/r wrist, l/r hip, l/r knee, l/r ankle).
constexpr int kTruthOf[12] = {9, 8, 10, 7, 11, 6, 3, 2, 4, 1, 5, 0};
}  // namespace

DetectorBehaviour MeasureShelfDetector(const ShelfData& data, const pose::OpenPoseConfig& grouping) {
    DetectorBehaviour b;
    std::array<double, 12> sq{};
    std::array<std::size_t, 12> sq_n{};
    for (std::size_t f = 0; f < data.detections.size(); ++f) {
        for (std::size_t c = 0; c < data.network.cameras.size(); ++c) {
            const CameraInfo& cam = data.network.cameras[c];
            const Intrinsics& k = *cam.color;
            const auto skeletons = pose::AssembleOpenPose(data.detections[f][c], pose::Body25Layout(), grouping);
            b.skeletons += skeletons.size();
            std::vector<char> used(skeletons.size(), 0);
            for (const ShelfPerson& p : data.truth[f]) {
                if (p.id < 0 || p.id >= 3) continue;
                std::array<Eigen::Vector2d, 12> px;
                std::array<bool, 12> in{};
                int inside = 0;
                Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18), hi = -lo;
                for (int j = 0; j < 12; ++j) {
                    const Eigen::Vector3d q = cam.T_world_cam.inverse() * p.joints[kTruthOf[j]];
                    if (!p.valid[kTruthOf[j]] || q.z() <= 0.1) continue;
                    px[j] = k.Project(q);
                    lo = lo.cwiseMin(px[j]), hi = hi.cwiseMax(px[j]);
                    in[j] = k.Contains(px[j]);
                    inside += in[j];
                }
                if (inside < 8) continue;
                const double size = std::max(1.0, hi.y() - lo.y());
                ++b.actor_views;
                b.size_px.Add(size);
                // The skeleton that fits best, as is or mirrored.
                int best = -1;
                bool best_mirrored = false;
                double best_err = 0.15;
                for (std::size_t s = 0; s < skeletons.size(); ++s)
                    for (bool mirrored : {false, true}) {
                        double sum = 0;
                        int n = 0;
                        for (int j = 0; j < 12; ++j) {
                            const int coco = DetectorBehaviourJoint(mirrored ? (j ^ 1) : j);
                            if (!in[j] || !skeletons[s].joints[coco].valid) continue;
                            sum += (skeletons[s].joints[coco].pixel - px[j]).norm() / size;
                            ++n;
                        }
                        if (n >= 4 && sum / n < best_err) best_err = sum / n, best = static_cast<int>(s), best_mirrored = mirrored;
                    }
                if (best < 0) {
                    ++b.actor_views_missed;
                    continue;
                }
                used[static_cast<std::size_t>(best)] = 1;
                b.whole_swaps += best_mirrored;
                const Skeleton2D& s = skeletons[static_cast<std::size_t>(best)];
                for (int j = 0; j < 12; ++j) {
                    if (!in[j]) continue;
                    ++b.joints[j];
                    const Joint2D& d = s.joints[DetectorBehaviourJoint(best_mirrored ? (j ^ 1) : j)];
                    if (!d.valid) {
                        ++b.missed[j];
                        continue;
                    }
                    const Eigen::Vector2d e = (d.pixel - px[j]) / size;
                    if (e.norm() > 0.1) {
                        ++b.gross[j];
                        b.gross_rel.Add(e.norm());
                        continue;
                    }
                    sq[j] += e.squaredNorm();
                    ++sq_n[j];
                    b.error_rel[j].Add(e.norm());
                }
            }
            for (char u : used) b.unmatched_skeletons += !u;
        }
        ++b.frames_processed;
    }
    for (int j = 0; j < 12; ++j) b.sigma_rel[j] = sq_n[j] ? std::sqrt(sq[j] / (2.0 * double(sq_n[j]))) : 0.0;
    return b;
}

std::string DetectorBehaviourMarkdown(const DetectorBehaviour& b) {
    std::string s = "| joint | seen | missed | gross (> 0.1 size) | σ per axis (/ size) | mean \\|e\\| (/ size) |\n"
                    "|---|---|---|---|---|---|\n";
    for (int j = 0; j < 12; ++j) {
        const auto n = double(std::max<std::size_t>(1, b.joints[j]));
        s += fmt::format("| {} | {} | {:.1f} % | {:.1f} % | {:.4f} | {:.4f} |\n",
                         JointName(static_cast<Joint>(DetectorBehaviourJoint(j))), b.joints[j], 100 * b.missed[j] / n,
                         100 * b.gross[j] / n, b.sigma_rel[j], b.error_rel[j].mean);
    }
    s += fmt::format("\nActors in view (>= 8 of 12 joints inside): {}; no skeleton matched: {} ({:.1f} %); matched "
                     "skeletons fitting better mirrored (left/right swapped): {} ({:.1f} %). Person size (box height "
                     "of the 12 joints): {:.0f} ± {:.0f} px; gross errors average {:.2f} of the size. 2D skeletons per view: {:.2f}, of which near no actor: "
                     "{:.2f} (the fourth person is not in the truth).\n",
                     b.actor_views, b.actor_views_missed, 100.0 * b.actor_views_missed / std::max<std::size_t>(1, b.actor_views),
                     b.whole_swaps, 100.0 * b.whole_swaps / std::max<std::size_t>(1, b.actor_views - b.actor_views_missed),
                     b.size_px.mean, b.size_px.Std(), b.gross_rel.mean, b.skeletons / std::max(1.0, 5 * b.frames_processed),
                     b.unmatched_skeletons / std::max(1.0, 5 * b.frames_processed));
    return s;
}

std::string DetectorBehaviourOracleYaml(const DetectorBehaviour& b) {
    std::size_t joints = 0, missed = 0, gross = 0;
    for (int j = 0; j < 12; ++j) joints += b.joints[j], missed += b.missed[j], gross += b.gross[j];
    const double n = double(std::max<std::size_t>(1, joints));
    // The face joints (not in the truth) take the shoulders' spread.
    std::array<double, 17> sigma{};
    const double face = 0.5 * (b.sigma_rel[0] + b.sigma_rel[1]);
    for (int j = 0; j < 5; ++j) sigma[static_cast<std::size_t>(j)] = face;
    for (int k = 0; k < 12; ++k) sigma[static_cast<std::size_t>(DetectorBehaviourJoint(k))] = b.sigma_rel[k];
    const double matched = double(std::max<std::size_t>(1, b.actor_views - b.actor_views_missed));
    std::string s = "oracle:\n";
    s += fmt::format("  relative_sigma: [{:.4f}]\n", fmt::join(sigma, ", "));
    s += fmt::format("  miss_probability: {:.4f}\n", missed / n);
    s += fmt::format("  gross_error_probability: {:.4f}\n", gross / n);
    s += fmt::format("  gross_error_rel: {:.4f}\n", b.gross_rel.mean);
    s += fmt::format("  swap_probability: {:.4f}\n", b.whole_swaps / matched);
    s += fmt::format("  person_miss_probability: {:.4f}\n",
                     double(b.actor_views_missed) / double(std::max<std::size_t>(1, b.actor_views)));
    return s;
}

std::string ShelfMarkdownReport(const ShelfResult& r, const ShelfConfig& config) {
    std::string s;
    s += "| method | actor 1 | actor 2 | actor 3 | average |\n|---|---|---|---|---|\n";
    s += fmt::format("| **percept** ({}) | **{:.1f}** | **{:.1f}** | **{:.1f}** | **{:.1f}** |\n", config.scored, r.Pcp(0),
                     r.Pcp(1), r.Pcp(2), r.PcpAverage());
    const ShelfPcpTally& q = r.four_d_protocol;
    s += fmt::format("| percept ({}), scored as 4D Association's evaluation code scores | {:.1f} | {:.1f} | {:.1f} | {:.1f} |\n",
                     config.scored, q.Pcp(0), q.Pcp(1), q.Pcp(2), q.Average());
    s += "| 4D Association (CVPR 2020), published | 99.0 | 96.2 | 97.6 | 97.6 |\n";
    s += "| MVPose (CVPR 2019), published | 98.8 | 94.1 | 97.8 | 96.9 |\n";
    s += "| VoxelPose (ECCV 2020), published | 99.3 | 94.1 | 97.6 | 97.0 |\n";
    s += "| Belagiannis 3DPS (CVPR 2014), published | 66.1 | 65.0 | 83.2 | 71.4 |\n\n";
    s += "PCP (%) per limb:\n\n| limb | actor 1 | actor 2 | actor 3 |\n|---|---|---|---|\n";
    for (std::size_t l = 0; l < ShelfLimbs().size(); ++l) {
        s += fmt::format("| {} |", ShelfLimbs()[l].name);
        for (int a = 0; a < 3; ++a) {
            const auto t = r.limb_total_by_type[a][l];
            s += t ? fmt::format(" {:.1f} |", 100.0 * double(r.limb_correct_by_type[a][l]) / double(t)) : " - |";
        }
        s += "\n";
    }
    s += fmt::format("\nActor-frames without any estimate: {} of {}, {} of {}, {} of {}. MPJPE of matched actors "
                     "over the 15 ground-truth joints: {:.1f} ± {:.1f} mm ({} joints).\n",
                     r.person_missed[0], r.person_frames[0], r.person_missed[1], r.person_frames[1], r.person_missed[2],
                     r.person_frames[2], 1000 * r.mpjpe_m.mean, 1000 * r.mpjpe_m.Std(), r.mpjpe_m.n);
    s += fmt::format("CLEAR MOT on the actors (pelvis within 0.5 m): MOTA {:.3f}, {} ID switches, {} misses, {} false "
                     "positives of {} actor-frames; {:.2f} people estimated per frame, {:.2f} in the truth.\n",
                     r.mot.Mota(), r.mot.id_switches, r.mot.misses, r.mot.false_positives, r.mot.ground_truth,
                     r.frames ? double(r.estimates) / double(r.frames) : 0.0,
                     r.frames ? double(r.truth_people) / double(r.frames) : 0.0);
    s += fmt::format("Speed after the CNN, one thread: {} frames (5 views each) in {:.2f} s = **{:.0f} frames/s** "
                     "(grouping {:.2f} s, master {:.2f} s).\n",
                     r.frames, r.seconds_grouping + r.seconds_master, r.FramesPerSecond(), r.seconds_grouping,
                     r.seconds_master);
    return s;
}

}  // namespace percept::eval
