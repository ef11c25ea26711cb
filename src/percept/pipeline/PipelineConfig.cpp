#include "percept/pipeline/PipelineConfig.hpp"

#include <cmath>

#include "percept/io/internal/Yaml.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace percept::pipeline {
namespace {

using io::internal::YamlMap;

double Positive(const YamlMap& m, const std::string& key, double fallback) {
    const double v = m.GetDouble(key, fallback);
    if (!(v > 0) || !std::isfinite(v)) m.Fail(key, "must be a finite number > 0");
    return v;
}

double NonNegative(const YamlMap& m, const std::string& key, double fallback) {
    const double v = m.GetDouble(key, fallback);
    if (!(v >= 0) || !std::isfinite(v)) m.Fail(key, "must be a finite number >= 0");
    return v;
}

double Probability(const YamlMap& m, const std::string& key, double fallback) {
    const double v = m.GetDouble(key, fallback);
    if (!(v >= 0 && v <= 1)) m.Fail(key, "must be in [0, 1]");
    return v;
}

// The `skeleton` section: where skeletons come from, and the depth-only skeleton's settings.
void ParseSkeleton(const YamlMap& m, PipelineConfig& c) {
    m.AllowOnly({"source", "forest", "stride", "min_joints", "hole_fill_px", "icp", "max_footprint_sigma_m", "fuse"});
    c.skeleton_source = m.GetString("source", c.skeleton_source);
    if (c.skeleton_source != "rgb" && c.skeleton_source != "depth" && c.skeleton_source != "both")
        m.Fail("source", "must be rgb, depth or both");
    c.body_part_forest = m.GetString("forest", c.body_part_forest);
    auto& d = c.depth_skeleton;
    d.stride = static_cast<int>(m.GetInt("stride", d.stride));
    if (d.stride < 1 || d.stride > 8) m.Fail("stride", "must be in [1, 8]");
    d.min_joints = static_cast<int>(m.GetInt("min_joints", d.min_joints));
    if (d.min_joints < 1 || d.min_joints > kNumJoints) m.Fail("min_joints", fmt::format("must be in [1, {}]", kNumJoints));
    d.view.hole_fill_px = static_cast<int>(m.GetInt("hole_fill_px", d.view.hole_fill_px));
    if (d.view.hole_fill_px < 0 || d.view.hole_fill_px > 20) m.Fail("hole_fill_px", "must be in [0, 20]");
    d.icp_enabled = m.GetBool("icp", d.icp_enabled);
    d.max_footprint_sigma_m = Positive(m, "max_footprint_sigma_m", d.max_footprint_sigma_m);
    c.depth_fuse = m.GetBool("fuse", c.depth_fuse);
    if (c.depth_fuse && c.skeleton_source == "rgb") m.Fail("fuse", "needs source depth or both");
}

// The `oracle` section.
void ParseOracle(const YamlMap& o, PipelineConfig& c) {
    o.AllowOnly({"pixel_sigma_px", "miss_probability", "occluded_report_probability", "occluded_sigma_px",
                 "swap_probability", "false_detections_per_frame", "min_joints", "latency_s", "latency_step_s", "seed",
                 "relative_sigma", "gross_error_probability", "gross_error_rel", "person_miss_probability"});
    auto& q = c.oracle;
    q.pixel_sigma_px = NonNegative(o, "pixel_sigma_px", q.pixel_sigma_px);
    q.miss_probability = Probability(o, "miss_probability", q.miss_probability);
    q.occluded_report_probability = Probability(o, "occluded_report_probability", q.occluded_report_probability);
    q.occluded_sigma_px = NonNegative(o, "occluded_sigma_px", q.occluded_sigma_px);
    q.swap_probability = Probability(o, "swap_probability", q.swap_probability);
    q.false_detections_per_frame = NonNegative(o, "false_detections_per_frame", q.false_detections_per_frame);
    if (q.false_detections_per_frame > 100) o.Fail("false_detections_per_frame", "must be at most 100 a frame");
    q.min_joints = static_cast<int>(o.GetInt("min_joints", q.min_joints));
    q.latency_ns = static_cast<Stamp>(NonNegative(o, "latency_s", 0.0) * 1e9);
    q.latency_step_ns = static_cast<Stamp>(NonNegative(o, "latency_step_s", 0.0) * 1e9);
    q.seed = static_cast<std::uint64_t>(o.GetInt("seed", static_cast<long long>(q.seed)));
    if (o.Has("relative_sigma")) {
        const auto v = o.GetDoubles("relative_sigma");
        if (v.size() != static_cast<std::size_t>(kNumCocoJoints))
            o.Fail("relative_sigma", fmt::format("needs {} values (COCO-17 order)", kNumCocoJoints));
        for (std::size_t j = 0; j < v.size(); ++j) {
            if (!(v[j] >= 0 && v[j] < 1)) o.Fail("relative_sigma", "values must be in [0, 1) (fractions of the person's height)");
            q.relative_sigma[j] = v[j];
        }
    }
    q.gross_error_probability = Probability(o, "gross_error_probability", q.gross_error_probability);
    q.gross_error_rel = NonNegative(o, "gross_error_rel", q.gross_error_rel);
    q.person_miss_probability = Probability(o, "person_miss_probability", q.person_miss_probability);
}

// The `posenet` section.
void ParsePoseNet(const YamlMap& p, PipelineConfig& c) {
    p.AllowOnly({"model", "input_sizes", "pose_score_threshold", "keypoint_score_threshold", "max_poses", "threads",
                 "letterbox", "duplicate_oks"});
    auto& q = c.posenet;
    q.model = p.GetString("model", q.model);
    if (p.Has("input_sizes")) {
        q.input_sizes.clear();
        for (double v : p.GetDoubles("input_sizes")) q.input_sizes.push_back(static_cast<int>(v));
    }
    q.pose_score_threshold = static_cast<float>(Probability(p, "pose_score_threshold", q.pose_score_threshold));
    q.keypoint_score_threshold = static_cast<float>(Probability(p, "keypoint_score_threshold", q.keypoint_score_threshold));
    q.max_poses = static_cast<int>(p.GetInt("max_poses", q.max_poses));
    q.threads = static_cast<int>(p.GetInt("threads", q.threads));
    q.letterbox = p.GetBool("letterbox", q.letterbox);
    q.duplicate_oks = static_cast<float>(Probability(p, "duplicate_oks", q.duplicate_oks));
}

// The `movenet` section.
void ParseMoveNet(const YamlMap& m, PipelineConfig& c) {
    m.AllowOnly({"model", "input_size", "pose_score_threshold", "keypoint_score_threshold", "threads", "duplicate_oks"});
    auto& q = c.movenet;
    q.model = m.GetString("model", q.model);
    q.input_size = static_cast<int>(m.GetInt("input_size", q.input_size));
    if (q.input_size < 32 || q.input_size % 32 != 0) m.Fail("input_size", "must be a positive multiple of 32");
    q.pose_score_threshold = static_cast<float>(Probability(m, "pose_score_threshold", q.pose_score_threshold));
    q.keypoint_score_threshold = static_cast<float>(Probability(m, "keypoint_score_threshold", q.keypoint_score_threshold));
    q.threads = static_cast<int>(m.GetInt("threads", q.threads));
    q.duplicate_oks = static_cast<float>(Probability(m, "duplicate_oks", q.duplicate_oks));
}

// The `lift` section.
void ParseLift(const YamlMap& l, PipelineConfig& c) {
    l.AllowOnly({"radius_px", "min_depth_m", "max_depth_m", "min_valid", "pixel_sigma_px", "prefer_near", "edge_gap_m",
                 "max_depth_from_median_m", "surface_offset_m", "axial_model_sigma_m"});
    auto& q = c.lift;
    q.radius_px = NonNegative(l, "radius_px", q.radius_px);
    q.min_depth_m = NonNegative(l, "min_depth_m", q.min_depth_m);
    q.max_depth_m = Positive(l, "max_depth_m", q.max_depth_m);
    q.min_valid = static_cast<int>(l.GetInt("min_valid", q.min_valid));
    q.pixel_sigma_px = Positive(l, "pixel_sigma_px", q.pixel_sigma_px);
    q.prefer_near = l.GetBool("prefer_near", q.prefer_near);
    q.edge_gap_m = Positive(l, "edge_gap_m", q.edge_gap_m);
    q.max_depth_from_median_m = NonNegative(l, "max_depth_from_median_m", q.max_depth_from_median_m);
    q.axial_model_sigma_m = NonNegative(l, "axial_model_sigma_m", q.axial_model_sigma_m);
    if (l.Has("surface_offset_m")) {
        const auto v = l.GetDoubles("surface_offset_m");
        if (v.size() != static_cast<std::size_t>(kNumJoints))
            l.Fail("surface_offset_m", fmt::format("needs {} values (COCO-17 order, then chest)", kNumJoints));
        for (std::size_t j = 0; j < v.size(); ++j) {
            if (!(v[j] >= 0 && v[j] < 0.3)) l.Fail("surface_offset_m", "values must be in [0, 0.3) m");
            q.surface_offset_m[j] = v[j];
        }
    }
}

// The `triangulation` section.
void ParseTriangulation(const YamlMap& t, PipelineConfig& c) {
    t.AllowOnly({"cauchy_scale_px", "pixel_sigma_px", "max_error_px", "sync_window_s", "association_gate_m"});
    c.triangulation.cauchy_scale_px = Positive(t, "cauchy_scale_px", c.triangulation.cauchy_scale_px);
    c.triangulation.pixel_sigma_px = Positive(t, "pixel_sigma_px", c.triangulation.pixel_sigma_px);
    c.triangulation.max_error_px = Positive(t, "max_error_px", c.triangulation.max_error_px);
    c.rgb_sync_window_s = Positive(t, "sync_window_s", c.rgb_sync_window_s);
    c.rgb_association_gate_m = Positive(t, "association_gate_m", c.rgb_association_gate_m);
}

// The `node` section.
void ParseNode(const YamlMap& n, PipelineConfig& c) {
    n.AllowOnly({"min_joints", "queue_depth"});
    c.min_joints = static_cast<int>(n.GetInt("min_joints", c.min_joints));
    c.queue_depth = static_cast<int>(n.GetInt("queue_depth", c.queue_depth));
    if (c.queue_depth < 1) n.Fail("queue_depth", "must be >= 1");
}

// The `detect` section.
void ParseDetect(const YamlMap& d, PipelineConfig& c) {
    d.AllowOnly({"enabled", "voxel_size_m", "ground_margin_m", "max_range_m", "cluster_tolerance_m", "min_points",
                 "max_points", "min_height_m", "max_height_m", "min_width_m", "max_width_m", "min_thickness_m",
                 "heads_min_distance_m",
                 "min_confidence", "max_candidates", "classifier_color", "classifier_ir"});
    auto& q = c.detector;
    c.people_detection = d.GetBool("enabled", c.people_detection);
    q.voxel_size_m = Positive(d, "voxel_size_m", q.voxel_size_m);
    q.ground_margin_m = NonNegative(d, "ground_margin_m", q.ground_margin_m);
    q.max_range_m = Positive(d, "max_range_m", q.max_range_m);
    q.cluster_tolerance_m = Positive(d, "cluster_tolerance_m", q.cluster_tolerance_m);
    q.min_points = static_cast<int>(d.GetInt("min_points", q.min_points));
    q.max_points = static_cast<int>(d.GetInt("max_points", q.max_points));
    if (q.min_points < 1 || q.max_points < q.min_points) d.Fail("max_points", "needs 1 <= min_points <= max_points");
    q.min_height_m = Positive(d, "min_height_m", q.min_height_m);
    q.max_height_m = Positive(d, "max_height_m", q.max_height_m);
    if (q.max_height_m <= q.min_height_m) d.Fail("max_height_m", "must be > min_height_m");
    q.min_width_m = NonNegative(d, "min_width_m", q.min_width_m);
    q.max_width_m = Positive(d, "max_width_m", q.max_width_m);
    q.min_thickness_m = NonNegative(d, "min_thickness_m", q.min_thickness_m);
    q.heads_min_distance_m = Positive(d, "heads_min_distance_m", q.heads_min_distance_m);
    q.min_confidence = d.GetDouble("min_confidence", q.min_confidence);
    const auto mc = d.GetInt("max_candidates", static_cast<long long>(q.max_candidates));
    if (mc < 1) d.Fail("max_candidates", "must be >= 1");
    q.max_candidates = static_cast<std::size_t>(mc);
    c.person_classifier_color = d.GetString("classifier_color", c.person_classifier_color);
    c.person_classifier_ir = d.GetString("classifier_ir", c.person_classifier_ir);
}

// The `people_tracker` section.
void ParsePeopleTracker(const YamlMap& t, PipelineConfig& c) {
    t.AllowOnly({"gate_probability", "acceleration_sigma", "position_sigma_m", "position_sigma_per_m",
                 "height_sigma_m", "confirm_hits", "confirm_window_s", "timeout_s", "report_timeout_s",
                 "new_track_min_distance_m"});
    auto& q = c.people_tracker;
    q.gate_probability = Probability(t, "gate_probability", q.gate_probability);
    if (q.gate_probability <= 0 || q.gate_probability >= 1) t.Fail("gate_probability", "must be in (0, 1)");
    q.acceleration_sigma = Positive(t, "acceleration_sigma", q.acceleration_sigma);
    q.position_sigma_m = Positive(t, "position_sigma_m", q.position_sigma_m);
    q.position_sigma_per_m = NonNegative(t, "position_sigma_per_m", q.position_sigma_per_m);
    q.height_sigma_m = Positive(t, "height_sigma_m", q.height_sigma_m);
    q.confirm_hits = static_cast<int>(t.GetInt("confirm_hits", q.confirm_hits));
    if (q.confirm_hits < 1) t.Fail("confirm_hits", "must be >= 1");
    q.confirm_window_s = Positive(t, "confirm_window_s", q.confirm_window_s);
    q.timeout_s = Positive(t, "timeout_s", q.timeout_s);
    q.report_timeout_s = Positive(t, "report_timeout_s", q.report_timeout_s);
    q.new_track_min_distance_m = NonNegative(t, "new_track_min_distance_m", q.new_track_min_distance_m);
}

// The `tracker` section.
void ParseTracker(const YamlMap& t, PipelineConfig& c) {
    t.AllowOnly({"gate_chi2", "confirm_hits", "timeout_s", "tentative_timeout_s", "default_joint_sigma_m",
                 "association_sigma_m", "min_joints_to_start", "new_track_min_distance_m", "merge_distance_m",
                 "joint_report_timeout_s", "min_reported_joints", "min_measurement_sigma_m", "joint_gate_chi2",
                 "reinit_after_rejections", "reacquire_timeout_s", "reacquire_distance_m",
                 "centroid_accel_variance", "joint_accel_variance", "joint_output", "alpha", "beta",
                 "bearing_update", "bearing_pixel_sigma_px", "bearing_gate_chi2", "bearing_single_view_s",
                 "confirm_views", "extremity_accel_scale", "fallen_height_m"});
    auto& q = c.tracker;
    auto count = [&](const char* key, int fallback, int min) {
        const auto v = t.GetInt(key, fallback);
        if (v < min) t.Fail(key, fmt::format("must be >= {}", min));
        return static_cast<int>(v);
    };
    q.gate_chi2 = Positive(t, "gate_chi2", q.gate_chi2);
    q.confirm_hits = count("confirm_hits", q.confirm_hits, 1);
    q.confirm_views = count("confirm_views", q.confirm_views, 0);
    q.extremity_accel_scale = Positive(t, "extremity_accel_scale", q.extremity_accel_scale);
    q.timeout_s = Positive(t, "timeout_s", q.timeout_s);
    q.tentative_timeout_s = Positive(t, "tentative_timeout_s", q.tentative_timeout_s);
    q.default_joint_sigma_m = Positive(t, "default_joint_sigma_m", q.default_joint_sigma_m);
    q.association_sigma_m = Positive(t, "association_sigma_m", q.association_sigma_m);
    q.min_joints_to_start = count("min_joints_to_start", q.min_joints_to_start, 1);
    q.new_track_min_distance_m = NonNegative(t, "new_track_min_distance_m", q.new_track_min_distance_m);
    q.merge_distance_m = NonNegative(t, "merge_distance_m", q.merge_distance_m);
    q.joint_report_timeout_s = Positive(t, "joint_report_timeout_s", q.joint_report_timeout_s);
    q.min_reported_joints = count("min_reported_joints", q.min_reported_joints, 1);
    q.fallen_height_m = NonNegative(t, "fallen_height_m", q.fallen_height_m);
    q.min_measurement_sigma_m = NonNegative(t, "min_measurement_sigma_m", q.min_measurement_sigma_m);
    q.joint_gate_chi2 = Positive(t, "joint_gate_chi2", q.joint_gate_chi2);
    q.reinit_after_rejections = count("reinit_after_rejections", q.reinit_after_rejections, 1);
    q.reacquire_timeout_s = NonNegative(t, "reacquire_timeout_s", q.reacquire_timeout_s);
    q.reacquire_distance_m = NonNegative(t, "reacquire_distance_m", q.reacquire_distance_m);
    q.centroid_motion.accel_variance = Positive(t, "centroid_accel_variance", q.centroid_motion.accel_variance);
    q.joint_filter.motion.accel_variance = Positive(t, "joint_accel_variance", q.joint_filter.motion.accel_variance);
    const std::string output = t.GetString("joint_output", "ukf");
    if (output == "alpha_beta") {
        c.joint_output = track::JointOutput::kAlphaBeta;
        q.keep_alpha_beta = true;
    } else if (output != "ukf") {
        t.Fail("joint_output", "must be 'ukf' or 'alpha_beta'");
    }
    // Distances a tracker can use: a sigma of kilometres overflows the covariances.
    for (const auto& [key, v] : {std::pair{"default_joint_sigma_m", q.default_joint_sigma_m},
                                 std::pair{"association_sigma_m", q.association_sigma_m},
                                 std::pair{"min_measurement_sigma_m", q.min_measurement_sigma_m}})
        if (!(v <= 10.0)) t.Fail(key, "must be at most 10 m");
    q.bearing_update = t.GetBool("bearing_update", q.bearing_update);
    q.bearing_pixel_sigma_px = Positive(t, "bearing_pixel_sigma_px", q.bearing_pixel_sigma_px);
    q.bearing_gate_chi2 = Positive(t, "bearing_gate_chi2", q.bearing_gate_chi2);
    q.bearing_single_view_s = NonNegative(t, "bearing_single_view_s", q.bearing_single_view_s);
    q.alpha = Positive(t, "alpha", q.alpha);
    q.beta = NonNegative(t, "beta", q.beta);
    if (q.alpha > 1 || q.beta >= 2) t.Fail(q.alpha > 1 ? "alpha" : "beta", "need 0 < alpha <= 1 and 0 <= beta < 2");
}

// The `faces` section.
void ParseFaces(const YamlMap& f, PipelineConfig& c) {
    f.AllowOnly({"enabled", "head_gate_m", "gallery", "likelihood", "accept_probability", "new_person_weight",
                 "detect_rate_hz", "detector", "save_gallery"});
    auto& q = c.faces;
    q.enabled = f.GetBool("enabled", q.enabled);
    q.head_gate_m = Positive(f, "head_gate_m", q.head_gate_m);
    q.gallery = f.GetString("gallery", q.gallery);
    q.save_gallery = f.GetBool("save_gallery", q.save_gallery);
    if (q.save_gallery && q.gallery.empty()) f.Fail("save_gallery", "needs a gallery file (faces.gallery)");
    if (const std::string l = f.GetString("likelihood", ""); !l.empty())
        q.identifier.likelihood = reid::ReadFaceLikelihood(l);
    q.identifier.accept_probability = Probability(f, "accept_probability", q.identifier.accept_probability);
    if (!(q.identifier.accept_probability > 0.5 && q.identifier.accept_probability < 1))
        f.Fail("accept_probability", "must be in (0.5, 1)");
    q.identifier.new_person_weight = Positive(f, "new_person_weight", q.identifier.new_person_weight);
    q.detect_rate_hz = NonNegative(f, "detect_rate_hz", q.detect_rate_hz);
    if (q.detect_rate_hz > 1000) f.Fail("detect_rate_hz", "must be at most 1000");
    if (f.Has("detector")) {
        const std::string d = f.GetString("detector", "");
        if (d != "ssd" && d != "hog") f.Fail("detector", "must be ssd or hog");
        q.detector = reid::ParseFaceDetectorKind(d);
    }
}

// The `master` section.
void ParseMaster(const YamlMap& m, PipelineConfig& c) {
    m.AllowOnly({"reorder_window_s", "camera_timeout_s", "max_stamp_jump_s", "deterministic"});
    c.reorder_window_s = NonNegative(m, "reorder_window_s", c.reorder_window_s);
    c.camera_timeout_s = Positive(m, "camera_timeout_s", c.camera_timeout_s);
    c.max_stamp_jump_s = Positive(m, "max_stamp_jump_s", c.max_stamp_jump_s);
    c.deterministic = m.GetBool("deterministic", c.deterministic);
}

}  // namespace

PipelineConfig ParsePipelineConfig(const std::string& text, const std::string& source) {
    PipelineConfig c;
    const YamlMap root(io::internal::LoadYamlString(text, source), source, "");
    root.AllowOnly({"estimator", "oracle", "posenet", "movenet", "lift", "triangulation", "node", "detect", "people_tracker",
                    "tracker", "master", "faces", "skeleton"});
    c.estimator = root.GetString("estimator", c.estimator);
    if (c.estimator != "oracle" && c.estimator != "posenet" && c.estimator != "movenet")
        root.Fail("estimator", "must be 'oracle', 'movenet' or 'posenet'");
    if (root.Has("oracle")) ParseOracle(root.GetMap("oracle"), c);
    if (root.Has("posenet")) ParsePoseNet(root.GetMap("posenet"), c);
    if (root.Has("movenet")) ParseMoveNet(root.GetMap("movenet"), c);
    if (root.Has("lift")) ParseLift(root.GetMap("lift"), c);
    if (root.Has("triangulation")) ParseTriangulation(root.GetMap("triangulation"), c);
    if (root.Has("node")) ParseNode(root.GetMap("node"), c);
    if (root.Has("detect")) ParseDetect(root.GetMap("detect"), c);
    if (root.Has("skeleton")) ParseSkeleton(root.GetMap("skeleton"), c);
    if (root.Has("people_tracker")) ParsePeopleTracker(root.GetMap("people_tracker"), c);
    if (root.Has("tracker")) ParseTracker(root.GetMap("tracker"), c);
    if (root.Has("faces")) ParseFaces(root.GetMap("faces"), c);
    if (root.Has("master")) ParseMaster(root.GetMap("master"), c);
    return c;
}

PipelineConfig LoadPipelineConfig(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) PERCEPT_THROW("cannot open pipeline config {}", file.string());
    std::stringstream ss;
    ss << in.rdbuf();
    return ParsePipelineConfig(ss.str(), file.string());
}

}  // namespace percept::pipeline
