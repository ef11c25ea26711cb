#include "percept/pipeline/PipelineConfig.hpp"

#include <cmath>

#include "percept/io/internal/ConfigSchema.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace percept::pipeline {
namespace {

using io::internal::AtLeast;
using io::internal::Choice;
using io::internal::ConfigKey;
using io::internal::ConfigSchema;
using io::internal::ConfigSection;
using io::internal::Custom;
using io::internal::Flag;
using io::internal::InRange;
using io::internal::NonNegative;
using io::internal::Number;
using io::internal::Numbers;
using io::internal::Positive;
using io::internal::Probability;
using io::internal::Rule;
using io::internal::Text;
using io::internal::YamlMap;
using C = PipelineConfig;
using Section = ConfigSection<C>;

// `get` for a member path: PERCEPT_AT(x.y) is a lambda giving c.x.y of a (const or not) config.
#define PERCEPT_AT(path) [](auto& c) -> auto& { return c.path; }

// A stamp member (ns) read and shown in seconds, >= 0.
ConfigKey<C> Seconds(const std::string& name, Stamp pose::OracleConfig::*member, const std::string& doc) {
    return Custom<C>(
        name,
        [name, member](const YamlMap& m, C& c) {
            const double s = m.GetDouble(name);
            if (!(s >= 0 && s <= 3600)) m.Fail(name, "must be in [0, 3600] s");
            c.oracle.*member = static_cast<Stamp>(std::llround(s * 1e9));
        },
        [member](const C& c) { return io::internal::FormatNumber(static_cast<double>(c.oracle.*member) * 1e-9); },
        "in [0, 3600] s", doc);
}

const ConfigSchema<C>& Schema() {
    static const ConfigSchema<C> schema({
        Section{"", "", {
            Choice<C>("estimator", PERCEPT_AT(estimator), std::vector<std::string>{"oracle", "movenet", "posenet"},
                      "The 2D pose estimator of every camera node: oracle (the ground truth of a simulation or of a\n"
                      "recording that has it, with the error model below), or a real CNN on color images: movenet\n"
                      "(MoveNet MultiPose, the better on real photos: docs/results-pose2d.md) or posenet."),
        }, {}},
        Section{"oracle", "the ground truth's error model (estimator: oracle)", {
            Number<C>("pixel_sigma_px", PERCEPT_AT(oracle.pixel_sigma_px), NonNegative(), "Gaussian noise on every reported joint"),
            Number<C>("miss_probability", PERCEPT_AT(oracle.miss_probability), Probability(), "a visible joint is not reported"),
            Number<C>("occluded_report_probability", PERCEPT_AT(oracle.occluded_report_probability), Probability(),
                      "an occluded joint is still reported (a CNN's guess) ..."),
            Number<C>("occluded_sigma_px", PERCEPT_AT(oracle.occluded_sigma_px), NonNegative(), "... with this much noise"),
            Number<C>("swap_probability", PERCEPT_AT(oracle.swap_probability), Probability(),
                      "a person's left and right sides swapped in a frame"),
            Number<C>("false_detections_per_frame", PERCEPT_AT(oracle.false_detections_per_frame),
                      Rule([](double v) { return v >= 0 && v <= 100; }, "in [0, 100] (at most 100 a frame)"),
                      "mean of a Poisson number of phantom people per frame"),
            Numbers<C>("relative_sigma", PERCEPT_AT(oracle.relative_sigma), InRange(0, 1, false, true), "COCO-17 order",
                       "per joint (COCO-17 order), x person height (config/oracle-shelf.yaml: measured on Shelf)"),
            Number<C>("gross_error_probability", PERCEPT_AT(oracle.gross_error_probability), Probability(),
                      "a reported joint far off ..."),
            Number<C>("gross_error_rel", PERCEPT_AT(oracle.gross_error_rel), NonNegative(), "... by this fraction of the person's height"),
            Number<C>("person_miss_probability", PERCEPT_AT(oracle.person_miss_probability), Probability(),
                      "a whole person not detected in a view"),
            Number<C>("min_joints", PERCEPT_AT(oracle.min_joints), InRange(0, kNumCocoJoints),
                      "people with fewer reported joints are not detected"),
            Seconds("latency_s", &pose::OracleConfig::latency_ns, "a result reaches the master this long after capture ..."),
            Seconds("latency_step_s", &pose::OracleConfig::latency_step_ns, "... plus i times this for camera i (network order)"),
            Number<C>("seed", PERCEPT_AT(oracle.seed), AtLeast(0), "the error stream: one seed, one sequence of errors"),
        }, {}},
        Section{"posenet", "PoseNet (estimator: posenet)", {
            Text<C>("model", PERCEPT_AT(posenet.model), "a TF.js model file", "found in models/ (scripts/fetch-models.sh)"),
            Numbers<C>("input_sizes", PERCEPT_AT(posenet.input_sizes),
                       Rule([](double v) { return v >= 33 && v <= 4097 && std::fmod(v - 1, 16) == 0; },
                            "16k + 1 (257, 385, 513, ...; at most 4097)"),
                       "", "several sizes: multi-scale, duplicates merged (duplicate_oks)"),
            Number<C>("pose_score_threshold", PERCEPT_AT(posenet.pose_score_threshold), Probability(), "poses below are dropped"),
            Number<C>("keypoint_score_threshold", PERCEPT_AT(posenet.keypoint_score_threshold), Probability(),
                      "joints below are kept but marked invalid"),
            Number<C>("max_poses", PERCEPT_AT(posenet.max_poses), InRange(1, 1000), "at most this many people a frame"),
            Number<C>("threads", PERCEPT_AT(posenet.threads), InRange(0, 1024),
                      "OpenCV threads, for the whole process (not per node); 0: OpenCV's default"),
            Flag<C>("letterbox", PERCEPT_AT(posenet.letterbox), "keep the aspect (pad); false squashes the frame to the square input"),
            Number<C>("duplicate_oks", PERCEPT_AT(posenet.duplicate_oks), Probability(),
                      "a pose this similar (OKS) to a stronger one, or its mirror, is dropped"),
        }, {}},
        Section{"movenet", "MoveNet MultiPose (estimator: movenet)", {
            Text<C>("model", PERCEPT_AT(movenet.model), "a TF.js model file", "found in models/ (scripts/fetch-models.sh)"),
            Number<C>("input_size", PERCEPT_AT(movenet.input_size),
                      Rule([](double v) { return v >= 32 && v <= 4096 && std::fmod(v, 32) == 0; },
                           "a positive multiple of 32 (at most 4096)"),
                      "the input's longer side; the aspect is kept"),
            Number<C>("pose_score_threshold", PERCEPT_AT(movenet.pose_score_threshold), Probability(),
                      "people below are dropped (chosen on the face-api photos)"),
            Number<C>("keypoint_score_threshold", PERCEPT_AT(movenet.keypoint_score_threshold), Probability(),
                      "joints below are kept but marked invalid"),
            Number<C>("threads", PERCEPT_AT(movenet.threads), InRange(0, 1024),
                      "OpenCV threads, for the whole process; 0: OpenCV's default"),
            Number<C>("duplicate_oks", PERCEPT_AT(movenet.duplicate_oks), Probability(),
                      "a pose this similar (OKS) to a stronger one, or its mirror, is dropped"),
        }, {}},
        Section{"lift", "2D joint -> 3D (seed thesis Eq. 4.2-4.4)", {
            Number<C>("radius_px", PERCEPT_AT(lift.radius_px), NonNegative(), "epsilon: median of the valid depths in this disc"),
            Number<C>("min_depth_m", PERCEPT_AT(lift.min_depth_m), NonNegative(), "depths outside [min, max] are invalid"),
            Number<C>("max_depth_m", PERCEPT_AT(lift.max_depth_m), Positive(), ""),
            Number<C>("min_valid", PERCEPT_AT(lift.min_valid), InRange(1, 10000), "fewer valid depths: the joint is missing (never guessed)"),
            Number<C>("pixel_sigma_px", PERCEPT_AT(lift.pixel_sigma_px), Positive(), "2D uncertainty of a joint with score 1 (grows as 1/score)"),
            Flag<C>("prefer_near", PERCEPT_AT(lift.prefer_near), "on a depth edge, the median of the nearer surface"),
            Number<C>("edge_gap_m", PERCEPT_AT(lift.edge_gap_m), Positive(), "a gap this wide in the sorted depths is an edge"),
            Number<C>("max_depth_from_median_m", PERCEPT_AT(lift.max_depth_from_median_m), NonNegative(),
                      "joints this far in depth from the skeleton's median are dropped"),
            Number<C>("axial_model_sigma_m", PERCEPT_AT(lift.axial_model_sigma_m), NonNegative(),
                      "joint-centre-behind-surface error added to the axial sigma"),
            Numbers<C>("surface_offset_m", PERCEPT_AT(lift.surface_offset_m), InRange(0, 0.3, false, true), "COCO-17 order, then chest",
                       "skin-to-joint-centre offset along the ray, per joint (COCO-17 order, then chest)"),
        }, [](const YamlMap& m, C& c) {
            if (!(c.lift.min_depth_m < c.lift.max_depth_m)) m.Fail("max_depth_m", "must be > min_depth_m");
        }},
        Section{"triangulation", "cameras without depth: joints triangulated across views", {
            Number<C>("cauchy_scale_px", PERCEPT_AT(triangulation.cauchy_scale_px), Positive(), "robust weight w = 1 / (1 + (e / c)^2)"),
            Number<C>("pixel_sigma_px", PERCEPT_AT(triangulation.pixel_sigma_px), Positive(),
                      "2D noise of a joint with score 1 (for the covariance)"),
            Number<C>("max_error_px", PERCEPT_AT(triangulation.max_error_px), Positive(),
                      "views reprojecting farther after refinement are dropped"),
            Number<C>("sync_window_s", PERCEPT_AT(rgb_sync_window_s), Positive(), "2D views this close in time are triangulated together"),
            Number<C>("association_gate_m", PERCEPT_AT(rgb_association_gate_m), Positive(),
                      "views are one person when their joints' rays pass this close (median)"),
        }, {}},
        Section{"node", "", {
            Number<C>("min_joints", PERCEPT_AT(min_joints), InRange(1, kNumJoints), "lifted skeletons with fewer 3D joints are not sent"),
            Number<C>("queue_depth", PERCEPT_AT(queue_depth), InRange(1, 1000), "frames waiting per node before the source waits"),
        }, {}},
        Section{"detect", "people detection in each depth camera's cloud (docs/detect.md)", {
            Flag<C>("enabled", PERCEPT_AT(people_detection), "nodes detect people; the master tracks them (people_tracks)"),
            Number<C>("voxel_size_m", PERCEPT_AT(detector.voxel_size_m), Positive(), "voxel grid"),
            Number<C>("ground_margin_m", PERCEPT_AT(detector.ground_margin_m), NonNegative(), "points this close to the floor are ground"),
            Number<C>("max_range_m", PERCEPT_AT(detector.max_range_m), Positive(), "farther points are ignored"),
            Number<C>("cluster_tolerance_m", PERCEPT_AT(detector.cluster_tolerance_m), Positive(), "Euclidean clustering distance"),
            Number<C>("min_points", PERCEPT_AT(detector.min_points), AtLeast(1), "voxels in a person"),
            Number<C>("max_points", PERCEPT_AT(detector.max_points), AtLeast(1), "voxels in a cluster (larger ones are dropped)"),
            Number<C>("min_height_m", PERCEPT_AT(detector.min_height_m), Positive(), "person height limits"),
            Number<C>("max_height_m", PERCEPT_AT(detector.max_height_m), Positive(), ""),
            Number<C>("min_width_m", PERCEPT_AT(detector.min_width_m), NonNegative(), "horizontal extent limits of a person"),
            Number<C>("max_width_m", PERCEPT_AT(detector.max_width_m), Positive(), ""),
            Number<C>("min_thickness_m", PERCEPT_AT(detector.min_thickness_m), NonNegative(), "flatter footprints are walls, doors, panels"),
            Number<C>("heads_min_distance_m", PERCEPT_AT(detector.heads_min_distance_m), Positive(),
                      "two heads in one cluster are at least this far apart"),
            Number<C>("min_confidence", PERCEPT_AT(detector.min_confidence), io::internal::AnyNumber(), "HOG + SVM score threshold"),
            Number<C>("max_candidates", PERCEPT_AT(detector.max_candidates), AtLeast(1),
                      "more person-sized candidates in a frame: clutter, no detections"),
            Text<C>("classifier_color", PERCEPT_AT(person_classifier_color), "a classifier file; \"\": none",
                    "model folders; \"\" for no classifier"),
            Text<C>("classifier_ir", PERCEPT_AT(person_classifier_ir), "a classifier file; \"\": none",
                    "for cameras with depth + IR and no color"),
        }, [](const YamlMap& m, C& c) {
            if (c.detector.max_points < c.detector.min_points) m.Fail("max_points", "needs 1 <= min_points <= max_points");
            if (c.detector.max_height_m <= c.detector.min_height_m) m.Fail("max_height_m", "must be > min_height_m");
            if (c.detector.max_width_m < c.detector.min_width_m) m.Fail("max_width_m", "must be >= min_width_m");
        }},
        Section{"skeleton", "where skeletons come from (docs/skeleton-depth.md)", {
            Choice<C>("source", PERCEPT_AT(skeleton_source), std::vector<std::string>{"rgb", "depth", "both"},
                      "rgb: the 2D estimator, lifted; depth: the depth-only skeleton of\n"
                      "every detected person (no 2D estimator); both: depth skeletons\n"
                      "where no RGB skeleton covers a detected person (the dark)"),
            Text<C>("forest", PERCEPT_AT(body_part_forest), "a forest file", "the body-part forest, in the model folders"),
            Number<C>("stride", PERCEPT_AT(depth_skeleton.stride), InRange(1, 8), "the forest labels every n-th pixel"),
            Number<C>("min_joints", PERCEPT_AT(depth_skeleton.min_joints), InRange(1, kNumJoints), "fewer joints found: no depth skeleton"),
            Number<C>("hole_fill_px", PERCEPT_AT(depth_skeleton.view.hole_fill_px), InRange(0, 20),
                      "virtual image holes filled from valid pixels this close"),
            Flag<C>("icp", PERCEPT_AT(depth_skeleton.icp_enabled), "fused views are registered by ICP (multi-view path)"),
            Number<C>("max_footprint_sigma_m", PERCEPT_AT(depth_skeleton.max_footprint_sigma_m), Positive(),
                      "a wider footprint is not one person: refused"),
            Flag<C>("fuse", PERCEPT_AT(depth_fuse), "also fuse each person's points of all cameras at the master\n"
                                           "(the multi-view skeleton at the depth level; one-process runs)"),
        }, [](const YamlMap& m, C& c) {
            if (c.depth_fuse && c.skeleton_source == "rgb") m.Fail("fuse", "needs source depth or both");
        }},
        Section{"people_tracker", "the master's people tracker (GNN + constant-velocity Kalman)", {
            Number<C>("gate_probability", PERCEPT_AT(people_tracker.gate_probability), InRange(0, 1, true, true),
                      "chi-square gate (2 dof) on the Mahalanobis distance"),
            Number<C>("acceleration_sigma", PERCEPT_AT(people_tracker.acceleration_sigma), Positive(), "m/s^2, white-noise acceleration"),
            Number<C>("position_sigma_m", PERCEPT_AT(people_tracker.position_sigma_m), Positive(), "detection noise at the camera ..."),
            Number<C>("position_sigma_per_m", PERCEPT_AT(people_tracker.position_sigma_per_m), NonNegative(), "... plus this per metre of range"),
            Number<C>("height_sigma_m", PERCEPT_AT(people_tracker.height_sigma_m), Positive(), ""),
            Number<C>("confirm_hits", PERCEPT_AT(people_tracker.confirm_hits), AtLeast(1), "detections before a track is reported"),
            Number<C>("confirm_window_s", PERCEPT_AT(people_tracker.confirm_window_s), Positive(), "... within this time"),
            Number<C>("timeout_s", PERCEPT_AT(people_tracker.timeout_s), Positive(), "a track unseen this long is removed ..."),
            Number<C>("report_timeout_s", PERCEPT_AT(people_tracker.report_timeout_s), Positive(), "... and reported only while seen within this"),
            Number<C>("new_track_min_distance_m", PERCEPT_AT(people_tracker.new_track_min_distance_m), NonNegative(),
                      "unmatched detections this close to a track start none"),
        }, {}},
        Section{"tracker", "the master's multi-view skeleton tracker", {
            Number<C>("gate_chi2", PERCEPT_AT(tracker.gate_chi2), Positive(), "association gate, chi-square 3 dof (p = 0.99999)"),
            Number<C>("confirm_hits", PERCEPT_AT(tracker.confirm_hits), AtLeast(1), "detections before a track is reported"),
            Number<C>("confirm_views", PERCEPT_AT(tracker.confirm_views), AtLeast(0),
                      "... or at once when first triangulated from this many views (0: off)"),
            Number<C>("timeout_s", PERCEPT_AT(tracker.timeout_s), Positive(), "a confirmed track unseen this long is removed ..."),
            Number<C>("tentative_timeout_s", PERCEPT_AT(tracker.tentative_timeout_s), Positive(), "... a tentative one this long"),
            Number<C>("reacquire_timeout_s", PERCEPT_AT(tracker.reacquire_timeout_s), NonNegative(), "a removed track's id is remembered this long ..."),
            Number<C>("reacquire_distance_m", PERCEPT_AT(tracker.reacquire_distance_m), NonNegative(),
                      "... and given back to a new track confirmed this close"),
            Number<C>("default_joint_sigma_m", PERCEPT_AT(tracker.default_joint_sigma_m), InRange(0, 10, true),
                      "for joints that come without a usable covariance"),
            Number<C>("association_sigma_m", PERCEPT_AT(tracker.association_sigma_m), InRange(0, 10, true),
                      "spread of a skeleton's centroid residual (association R)"),
            Number<C>("min_joints_to_start", PERCEPT_AT(tracker.min_joints_to_start), AtLeast(1),
                      "partial skeletons update tracks but do not start them"),
            Number<C>("new_track_min_distance_m", PERCEPT_AT(tracker.new_track_min_distance_m), NonNegative(),
                      "nor start one this close to an existing track"),
            Number<C>("merge_distance_m", PERCEPT_AT(tracker.merge_distance_m), NonNegative(),
                      "two tracks this close (median joint distance) are merged"),
            Number<C>("joint_report_timeout_s", PERCEPT_AT(tracker.joint_report_timeout_s), Positive(), "joints unmeasured longer are not reported"),
            Number<C>("min_reported_joints", PERCEPT_AT(tracker.min_reported_joints), AtLeast(1),
                      "tracks with fewer current joints coast unreported"),
            Number<C>("fallen_height_m", PERCEPT_AT(tracker.fallen_height_m), NonNegative(),
                      "a track whose highest joint is below this is flagged fallen; 0: off"),
            Number<C>("min_measurement_sigma_m", PERCEPT_AT(tracker.min_measurement_sigma_m), InRange(0, 10),
                      "added to every joint measurement's sigma (model error)"),
            Number<C>("joint_gate_chi2", PERCEPT_AT(tracker.joint_gate_chi2), Positive(),
                      "a joint measurement this far from its prediction is an outlier ..."),
            Number<C>("reinit_after_rejections", PERCEPT_AT(tracker.reinit_after_rejections), AtLeast(1),
                      "... unless this many come in a row: the joint filter restarts"),
            Number<C>("centroid_accel_variance", PERCEPT_AT(tracker.centroid_motion.accel_variance), Positive(),
                      "m^2/s^4, constant-velocity process noise of the centroid"),
            Number<C>("joint_accel_variance", PERCEPT_AT(tracker.joint_filter.motion.accel_variance), Positive(),
                      "m^2/s^4, of each joint's UKF (limbs accelerate more)"),
            Number<C>("extremity_accel_scale", PERCEPT_AT(tracker.extremity_accel_scale), Positive(),
                      "wrists and ankles: that times 2 (chosen on the RGB-only simulator, checked on Shelf)"),
            Flag<C>("bearing_update", PERCEPT_AT(tracker.bearing_update),
                    "RGB-only cameras: update joints with each view's pixel (bearing-only UKF) ..."),
            Number<C>("bearing_pixel_sigma_px", PERCEPT_AT(tracker.bearing_pixel_sigma_px), Positive(),
                      "... of this noise at score 1 (grows as 1/score) ..."),
            Number<C>("bearing_gate_chi2", PERCEPT_AT(tracker.bearing_gate_chi2), Positive(),
                      "... gated per view (2 dof, p = 0.999); false: with the triangulated joint"),
            Number<C>("bearing_single_view_s", PERCEPT_AT(tracker.bearing_single_view_s), NonNegative(),
                      "a joint one view sees takes its bearing this long after its last triangulation"),
            Choice<C>("joint_output", PERCEPT_AT(joint_output),
                      std::vector<std::pair<std::string, track::JointOutput>>{{"ukf", track::JointOutput::kUkf},
                                                                              {"alpha_beta", track::JointOutput::kAlphaBeta}},
                      "what tracks.jsonl reports per joint: ukf, or alpha_beta (seed Algorithm 2)"),
            Number<C>("alpha", PERCEPT_AT(tracker.alpha), InRange(0, 1, true), "the alpha-beta filter's gains"),
            Number<C>("beta", PERCEPT_AT(tracker.beta), InRange(0, 2, false, true), "alpha^2 / (2 - alpha), the Benedict-Bordner pair"),
        }, [](const YamlMap&, C& c) {
            if (c.joint_output == track::JointOutput::kAlphaBeta) c.tracker.keep_alpha_beta = true;
        }},
        Section{"faces", "re-identification by face in the master (docs/reid.md)", {
            Flag<C>("enabled", PERCEPT_AT(faces.enabled), "faces the nodes send are put on tracks and identified"),
            Number<C>("head_gate_m", PERCEPT_AT(faces.head_gate_m), Positive(), "a face goes to the track whose head is nearest, within this"),
            Text<C>("gallery", PERCEPT_AT(faces.gallery), "a gallery file; \"\": none",
                    "a gallery of named people (percept faces enroll); \"\": learn online only"),
            Flag<C>("save_gallery", PERCEPT_AT(faces.save_gallery),
                    "at the end, write every identity (named and learnt) back to the gallery"),
            Custom<C>("likelihood",
                      [](const YamlMap& m, C& c) {
                          c.faces.likelihood_file = m.GetString("likelihood");
                          if (!c.faces.likelihood_file.empty())
                              c.faces.identifier.likelihood = reid::ReadFaceLikelihood(c.faces.likelihood_file);
                      },
                      [](const C& c) { return io::internal::FormatString(c.faces.likelihood_file); },
                      "a likelihood file; \"\": the shipped one",
                      "a likelihood file (percept faces fit-likelihood); \"\": the shipped one"),
            Number<C>("accept_probability", PERCEPT_AT(faces.identifier.accept_probability), InRange(0.5, 1, true, true),
                      "a track takes an identity above this posterior (seed Sec. 5.2.5)"),
            Number<C>("new_person_weight", PERCEPT_AT(faces.identifier.new_person_weight), Positive(),
                      "c of Eq. 5.5: larger makes \"a new person\" likelier"),
            Number<C>("detect_rate_hz", PERCEPT_AT(faces.detect_rate_hz), InRange(0, 1000),
                      "movenet/posenet on RGB-D cameras: real faces looked for at most this often; 0: never"),
            Choice<C>("detector", PERCEPT_AT(faces.detector),
                      std::vector<std::pair<std::string, reid::FaceDetectorKind>>{{"ssd", reid::FaceDetectorKind::kSsd},
                                                                                 {"hog", reid::FaceDetectorKind::kHog}},
                      "face detector in head regions: ssd (face-api's SSD MobileNet v1) or hog (dlib's)"),
        }, [](const YamlMap& m, C& c) {
            if (c.faces.save_gallery && c.faces.gallery.empty()) m.Fail("save_gallery", "needs a gallery file (faces.gallery)");
        }},
        Section{"master", "", {
            Number<C>("reorder_window_s", PERCEPT_AT(reorder_window_s), NonNegative(), "inputs are held this long and released in stamp order"),
            Number<C>("camera_timeout_s", PERCEPT_AT(camera_timeout_s), Positive(), "a camera silent this long counts as stopped"),
            Number<C>("max_stamp_jump_s", PERCEPT_AT(max_stamp_jump_s), Positive(), "a forward jump larger than this is counted and dropped"),
            Flag<C>("deterministic", PERCEPT_AT(deterministic),
                    "one thread, frames in order (tests); threaded runs give the same result"),
        }, {}},
    });
    return schema;
}

#undef PERCEPT_AT

const char* const kYamlHeader =
    "The main job's configuration (percept demo / run / eval --config FILE).\n"
    "Every key is optional; the values below are the defaults. An unknown key or a bad value is an\n"
    "error that names the file, the line and the key. See docs/pipeline.md; every key, with what it\n"
    "allows, is in docs/config.md. Written by `percept config show` (tests hold it to the defaults).";

}  // namespace

PipelineConfig ParsePipelineConfig(const std::string& text, const std::string& source) {
    PipelineConfig c;
    const YamlMap root(io::internal::LoadYamlString(text, source), source, "");
    Schema().Read(root, c);
    return c;
}

std::string PipelineConfigYaml(const PipelineConfig& config) { return Schema().Yaml(config, kYamlHeader); }

std::string PipelineConfigReference() {
    return Schema().Markdown(
        PipelineConfig{}, "Configuration reference: the main job",
        "Every key of the main job's YAML (`percept demo / run / eval --config FILE`, `percept node` and\n"
        "`percept master`): its default, what it allows and what it does. Every key is optional. An\n"
        "unknown key, a value of the wrong type or one outside what it allows is an error naming the\n"
        "file, the line and the key. [config/pipeline.yaml](../config/pipeline.yaml) is the same with\n"
        "every default; `percept config show --config FILE` prints a file's effective configuration.\n"
        "This page is written by `percept config reference` from the table in\n"
        "src/percept/pipeline/PipelineConfig.cpp (a test holds it to that).");
}

PipelineConfig LoadPipelineConfig(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) PERCEPT_THROW("cannot open pipeline config {}", file.string());
    std::stringstream ss;
    ss << in.rdbuf();
    return ParsePipelineConfig(ss.str(), file.string());
}

}  // namespace percept::pipeline
