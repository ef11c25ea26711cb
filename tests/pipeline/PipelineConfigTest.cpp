// The main job's YAML: the shipped file documents every key with its default; mistakes are
// errors that name the file, the line and the key.
#include "percept/core/Error.hpp"
#include "percept/pipeline/PipelineConfig.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace percept::pipeline {
namespace {

std::string ErrorOf(const std::string& yaml) {
    try {
        ParsePipelineConfig(yaml, "net.yaml");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(PipelineConfig, TheShippedFileListsTheDefaults) {
    const PipelineConfig shipped = LoadPipelineConfig(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/pipeline.yaml");
    const PipelineConfig d;
    EXPECT_EQ(shipped.estimator, d.estimator);
    EXPECT_EQ(shipped.oracle.pixel_sigma_px, d.oracle.pixel_sigma_px);
    EXPECT_EQ(shipped.oracle.false_detections_per_frame, d.oracle.false_detections_per_frame);
    EXPECT_EQ(shipped.oracle.seed, d.oracle.seed);
    EXPECT_EQ(shipped.posenet.input_sizes, d.posenet.input_sizes);
    EXPECT_EQ(shipped.movenet.input_size, d.movenet.input_size);
    EXPECT_EQ(shipped.movenet.pose_score_threshold, d.movenet.pose_score_threshold);
    EXPECT_EQ(shipped.tracker.bearing_update, d.tracker.bearing_update);
    EXPECT_EQ(shipped.tracker.extremity_accel_scale, d.tracker.extremity_accel_scale);
    EXPECT_EQ(shipped.tracker.confirm_views, d.tracker.confirm_views);
    EXPECT_EQ(shipped.tracker.bearing_pixel_sigma_px, d.tracker.bearing_pixel_sigma_px);
    EXPECT_EQ(shipped.lift.radius_px, d.lift.radius_px);
    EXPECT_EQ(shipped.lift.surface_offset_m, d.lift.surface_offset_m);
    EXPECT_EQ(shipped.lift.max_depth_from_median_m, d.lift.max_depth_from_median_m);
    EXPECT_EQ(shipped.lift.axial_model_sigma_m, d.lift.axial_model_sigma_m);
    EXPECT_EQ(shipped.tracker.min_measurement_sigma_m, d.tracker.min_measurement_sigma_m);
    EXPECT_EQ(shipped.triangulation.max_error_px, d.triangulation.max_error_px);
    EXPECT_EQ(shipped.rgb_sync_window_s, d.rgb_sync_window_s);
    EXPECT_EQ(shipped.min_joints, d.min_joints);
    EXPECT_EQ(shipped.queue_depth, d.queue_depth);
    EXPECT_EQ(shipped.faces.enabled, d.faces.enabled);
    EXPECT_EQ(shipped.faces.head_gate_m, d.faces.head_gate_m);
    EXPECT_EQ(shipped.faces.gallery, d.faces.gallery);
    EXPECT_EQ(shipped.faces.identifier.accept_probability, d.faces.identifier.accept_probability);
    EXPECT_EQ(shipped.faces.identifier.new_person_weight, d.faces.identifier.new_person_weight);
    EXPECT_EQ(shipped.faces.detect_rate_hz, d.faces.detect_rate_hz);
    EXPECT_EQ(shipped.faces.detector, d.faces.detector);
    EXPECT_EQ(shipped.faces.save_gallery, d.faces.save_gallery);
    EXPECT_EQ(shipped.skeleton_source, d.skeleton_source);
    EXPECT_EQ(shipped.body_part_forest, d.body_part_forest);
    EXPECT_EQ(shipped.depth_skeleton.stride, d.depth_skeleton.stride);
    EXPECT_EQ(shipped.depth_skeleton.min_joints, d.depth_skeleton.min_joints);
    EXPECT_EQ(shipped.depth_skeleton.view.hole_fill_px, d.depth_skeleton.view.hole_fill_px);
    EXPECT_EQ(shipped.depth_skeleton.icp_enabled, d.depth_skeleton.icp_enabled);
    EXPECT_EQ(shipped.depth_skeleton.max_footprint_sigma_m, d.depth_skeleton.max_footprint_sigma_m);
    EXPECT_EQ(shipped.depth_fuse, d.depth_fuse);
    const auto& t = shipped.tracker;
    const track::SkeletonTrackerConfig dt;
    EXPECT_EQ(t.gate_chi2, dt.gate_chi2);
    EXPECT_EQ(t.confirm_hits, dt.confirm_hits);
    EXPECT_EQ(t.timeout_s, dt.timeout_s);
    EXPECT_EQ(t.reacquire_timeout_s, dt.reacquire_timeout_s);
    EXPECT_EQ(t.reacquire_distance_m, dt.reacquire_distance_m);
    EXPECT_EQ(t.association_sigma_m, dt.association_sigma_m);
    EXPECT_EQ(t.min_joints_to_start, dt.min_joints_to_start);
    EXPECT_EQ(t.new_track_min_distance_m, dt.new_track_min_distance_m);
    EXPECT_EQ(t.merge_distance_m, dt.merge_distance_m);
    EXPECT_EQ(t.joint_gate_chi2, dt.joint_gate_chi2);
    EXPECT_EQ(t.reinit_after_rejections, dt.reinit_after_rejections);
    EXPECT_EQ(t.centroid_motion.accel_variance, dt.centroid_motion.accel_variance);
    EXPECT_EQ(t.joint_filter.motion.accel_variance, dt.joint_filter.motion.accel_variance);
    EXPECT_EQ(shipped.reorder_window_s, d.reorder_window_s);
    EXPECT_EQ(shipped.max_stamp_jump_s, d.max_stamp_jump_s);
    EXPECT_EQ(shipped.deterministic, d.deterministic);
    // people detection and tracking
    EXPECT_EQ(shipped.people_detection, d.people_detection);
    EXPECT_EQ(shipped.person_classifier_color, d.person_classifier_color);
    EXPECT_EQ(shipped.person_classifier_ir, d.person_classifier_ir);
    const auto& q = shipped.detector;
    const detect::PeopleDetectorConfig dq;
    EXPECT_EQ(q.voxel_size_m, dq.voxel_size_m);
    EXPECT_EQ(q.ground_margin_m, dq.ground_margin_m);
    EXPECT_EQ(q.max_range_m, dq.max_range_m);
    EXPECT_EQ(q.cluster_tolerance_m, dq.cluster_tolerance_m);
    EXPECT_EQ(q.min_points, dq.min_points);
    EXPECT_EQ(q.max_points, dq.max_points);
    EXPECT_EQ(q.min_height_m, dq.min_height_m);
    EXPECT_EQ(q.max_height_m, dq.max_height_m);
    EXPECT_EQ(q.min_width_m, dq.min_width_m);
    EXPECT_EQ(q.max_width_m, dq.max_width_m);
    EXPECT_EQ(q.min_thickness_m, dq.min_thickness_m);
    EXPECT_EQ(q.heads_min_distance_m, dq.heads_min_distance_m);
    EXPECT_EQ(q.min_confidence, dq.min_confidence);
    EXPECT_EQ(q.max_candidates, dq.max_candidates);
    const auto& p = shipped.people_tracker;
    const track::PeopleTrackerConfig dp;
    EXPECT_EQ(p.gate_probability, dp.gate_probability);
    EXPECT_EQ(p.acceleration_sigma, dp.acceleration_sigma);
    EXPECT_EQ(p.position_sigma_m, dp.position_sigma_m);
    EXPECT_EQ(p.position_sigma_per_m, dp.position_sigma_per_m);
    EXPECT_EQ(p.height_sigma_m, dp.height_sigma_m);
    EXPECT_EQ(p.confirm_hits, dp.confirm_hits);
    EXPECT_EQ(p.confirm_window_s, dp.confirm_window_s);
    EXPECT_EQ(p.timeout_s, dp.timeout_s);
    EXPECT_EQ(p.report_timeout_s, dp.report_timeout_s);
    EXPECT_EQ(p.new_track_min_distance_m, dp.new_track_min_distance_m);
}

TEST(PipelineConfig, ValuesAreRead) {
    const PipelineConfig c = ParsePipelineConfig(
        "estimator: posenet\ntracker: {confirm_hits: 5, timeout_s: 2.5}\n"
        "oracle: {latency_s: 0.05, latency_step_s: 0.01}\nmaster: {deterministic: true}\n",
        "net.yaml");
    EXPECT_EQ(c.estimator, "posenet");
    EXPECT_EQ(c.tracker.confirm_hits, 5);
    EXPECT_EQ(c.tracker.timeout_s, 2.5);
    EXPECT_EQ(c.oracle.latency_ns, 50'000'000);
    EXPECT_EQ(c.oracle.latency_step_ns, 10'000'000);
    EXPECT_TRUE(c.deterministic);
    const PipelineConfig ab = ParsePipelineConfig("tracker: {joint_output: alpha_beta, alpha: 0.4}\n", "ab.yaml");
    EXPECT_EQ(ab.joint_output, track::JointOutput::kAlphaBeta);
    EXPECT_TRUE(ab.tracker.keep_alpha_beta);
    EXPECT_EQ(ab.tracker.alpha, 0.4);
}

// The shipped calibrated oracle (config/oracle-shelf.yaml) parses and holds its measured values.
TEST(PipelineConfig, TheShelfCalibratedOracleLoads) {
    const PipelineConfig c = LoadPipelineConfig(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/oracle-shelf.yaml");
    EXPECT_EQ(c.oracle.pixel_sigma_px, 0.0);
    EXPECT_GT(c.oracle.relative_sigma[Index(Joint::kRightHip)], 0.0);
    EXPECT_GT(c.oracle.person_miss_probability, 0.0);
    EXPECT_GT(c.oracle.gross_error_probability, 0.0);
    EXPECT_EQ(c.tracker.confirm_hits, PipelineConfig{}.tracker.confirm_hits);  // the rest: defaults
}

TEST(PipelineConfig, MistakesNameTheFileLineAndKey) {
    const std::string unknown = ErrorOf("tracker:\n  gate_chi: 3\n");
    EXPECT_NE(unknown.find("net.yaml"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("gate_chi"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("2"), std::string::npos) << unknown;  // the line
    EXPECT_NE(ErrorOf("bogus: 1\n").find("bogus"), std::string::npos);
    EXPECT_NE(ErrorOf("estimator: openpose\n").find("estimator"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: {timeout_s: -1}\n").find("timeout_s"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: {confirm_hits: 0}\n").find("confirm_hits"), std::string::npos);
    EXPECT_NE(ErrorOf("oracle: {miss_probability: 1.5}\n").find("miss_probability"), std::string::npos);
    EXPECT_NE(ErrorOf("lift: {surface_offset_m: [0.1, 0.2]}\n").find("surface_offset_m"), std::string::npos);
    EXPECT_NE(ErrorOf("node: {queue_depth: 0}\n").find("queue_depth"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: {timeout_s: abc}\n").find("timeout_s"), std::string::npos);
    EXPECT_NE(ErrorOf("oracle: {relative_sigma: [0.1, 0.2]}\n").find("17 values"), std::string::npos);
    EXPECT_NE(ErrorOf("oracle: {person_miss_probability: -0.1}\n").find("person_miss_probability"), std::string::npos);
    EXPECT_NE(ErrorOf("triangulation: {association_gate_m: 0}\n").find("association_gate_m"), std::string::npos);
    EXPECT_NE(ErrorOf("posenet: {duplicate_oks: 2}\n").find("duplicate_oks"), std::string::npos);
    EXPECT_NE(ErrorOf("movenet: {input_size: 250}\n").find("multiple of 32"), std::string::npos);
    EXPECT_NE(ErrorOf("oracle: {false_detections_per_frame: 1e9}\n").find("at most 100"), std::string::npos);
    EXPECT_NE(ErrorOf("skeleton: {source: infrared}\n").find("rgb, depth or both"), std::string::npos);
    EXPECT_NE(ErrorOf("skeleton: {stride: 0}\n").find("stride"), std::string::npos);
    EXPECT_NE(ErrorOf("skeleton: {min_joints: 40}\n").find("min_joints"), std::string::npos);
    EXPECT_NE(ErrorOf("skeleton: {max_footprint_sigma_m: -1}\n").find("max_footprint_sigma_m"), std::string::npos);
    EXPECT_NE(ErrorOf("skeleton: {fuse: true}\n").find("needs source depth or both"), std::string::npos);
    EXPECT_NE(ErrorOf("skeleton: {source: depth, fuse: maybe}\n").find("fuse"), std::string::npos);
    EXPECT_TRUE(ParsePipelineConfig("skeleton: {source: depth, fuse: true}\n", "x").depth_fuse);
    EXPECT_EQ(ParsePipelineConfig("skeleton: {source: both, stride: 2}\n", "x").skeleton_source, "both");
    // Duplicate keys (the last silently won), absurd nesting, alias bombs.
    EXPECT_NE(ErrorOf("tracker:\n  timeout_s: 1\n  timeout_s: 2\n").find("net.yaml:3: duplicate key 'timeout_s'"),
              std::string::npos);
    EXPECT_NE(ErrorOf("a: " + std::string(100, '[') + std::string(100, ']') + "\n").find("nested deeper"), std::string::npos);
    std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
    for (char c = 'b'; c <= 'h'; ++c)
        bomb += std::string(1, c) + ": &" + c + " [*" + char(c - 1) + ", *" + char(c - 1) + ", *" + char(c - 1) + ", *" +
                char(c - 1) + ", *" + char(c - 1) + ", *" + char(c - 1) + ", *" + char(c - 1) + ", *" + char(c - 1) +
                ", *" + char(c - 1) + ", *" + char(c - 1) + "]\n";
    EXPECT_NE(ErrorOf(bomb).find("YAML nodes"), std::string::npos);
    EXPECT_NE(ErrorOf("estimator: openpose\n").find("'movenet'"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: {bearing_gate_chi2: 0}\n").find("bearing_gate_chi2"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: {extremity_accel_scale: -1}\n").find("extremity_accel_scale"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: {joint_output: kalman}\n").find("joint_output"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: {alpha: 1.5}\n").find("alpha"), std::string::npos);
    EXPECT_NE(ErrorOf("master: {max_stamp_jump_s: .inf}\n").find("finite"), std::string::npos);  // dropped 559 of 573
    EXPECT_NE(ErrorOf("tracker: {timeout_s: .nan}\n").find("timeout_s"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: [1, 2\n"), "");  // malformed YAML
    EXPECT_THROW(LoadPipelineConfig("/nonexistent/net.yaml"), Error);
}

}  // namespace
}  // namespace percept::pipeline
