// The main job's YAML: the shipped file documents every key with its default; mistakes are
// errors that name the file, the line and the key.
#include "percept/core/Error.hpp"
#include "percept/pipeline/PipelineConfig.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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

std::string ReadText(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// One definition per key: the table in PipelineConfig.cpp writes the shipped file and the
// reference; neither may drift from the struct's defaults or from the parser.
TEST(PipelineConfig, TheShippedFileIsTheDefaultsAsTheTableWritesThem) {
    const auto file = std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/pipeline.yaml";
    EXPECT_EQ(ReadText(file), PipelineConfigYaml(PipelineConfig{}))
        << "regenerate it: percept config show > config/pipeline.yaml";
    // And what it holds reads back to the defaults.
    EXPECT_EQ(PipelineConfigYaml(LoadPipelineConfig(file)), PipelineConfigYaml(PipelineConfig{}));
}

TEST(PipelineConfig, TheReferenceIsWhatTheTableWrites) {
    EXPECT_EQ(ReadText(std::filesystem::path(PERCEPT_SOURCE_DIR) / "docs/config.md"), PipelineConfigReference())
        << "regenerate it: percept config reference > docs/config.md";
}

// What a configuration writes reads back to the same configuration, for values other than
// the defaults too (units converted, enums, lists, strings YAML would read as other types).
TEST(PipelineConfig, WrittenConfigurationsReadBackTheSame) {
    const PipelineConfig c = ParsePipelineConfig(
        "estimator: movenet\n"
        "oracle: {latency_s: 0.0125, seed: 77, relative_sigma: [0.01, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.5]}\n"
        "posenet: {input_sizes: [257, 513], pose_score_threshold: 0.3, letterbox: false}\n"
        "detect: {classifier_color: \"\", classifier_ir: \"yes\", max_candidates: 7, min_confidence: -0.25}\n"
        "skeleton: {source: both, fuse: true, stride: 2}\n"
        "tracker: {joint_output: alpha_beta, alpha: 0.25, beta: 0.0357142857142857}\n"
        "faces: {detector: hog, gallery: \"people: the lab.db\", save_gallery: true}\n"
        "master: {max_stamp_jump_s: 1e-3}\n",
        "x.yaml");
    EXPECT_EQ(c.person_classifier_ir, "yes");
    EXPECT_EQ(c.oracle.latency_ns, 12'500'000);
    EXPECT_EQ(c.faces.detector, reid::FaceDetectorKind::kHog);
    const std::string yaml = PipelineConfigYaml(c);
    const PipelineConfig back = ParsePipelineConfig(yaml, "written.yaml");
    EXPECT_EQ(PipelineConfigYaml(back), yaml);
    EXPECT_EQ(back.person_classifier_ir, "yes");
    EXPECT_EQ(back.person_classifier_color, "");
    EXPECT_EQ(back.faces.gallery, "people: the lab.db");
    EXPECT_EQ(back.oracle.latency_ns, 12'500'000);
    EXPECT_EQ(back.oracle.seed, 77u);
    EXPECT_EQ(back.posenet.input_sizes, (std::vector<int>{257, 513}));
    EXPECT_FLOAT_EQ(back.posenet.pose_score_threshold, 0.3f);
    EXPECT_EQ(back.tracker.beta, c.tracker.beta);
    EXPECT_EQ(back.joint_output, track::JointOutput::kAlphaBeta);
    EXPECT_TRUE(back.tracker.keep_alpha_beta);
    EXPECT_EQ(back.max_stamp_jump_s, 1e-3);
    EXPECT_EQ(back.detector.max_candidates, 7u);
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
    EXPECT_NE(ErrorOf("estimator: openpose\n").find("must be oracle, movenet or posenet"), std::string::npos);
    // Rules the table added where the parser took anything.
    EXPECT_NE(ErrorOf("posenet: {input_sizes: [300]}\n").find("16k + 1"), std::string::npos);
    EXPECT_NE(ErrorOf("posenet: {input_sizes: []}\n").find("at least one"), std::string::npos);
    EXPECT_NE(ErrorOf("posenet: {threads: -2}\n").find("threads"), std::string::npos);
    EXPECT_NE(ErrorOf("node: {min_joints: 0}\n").find("min_joints"), std::string::npos);
    EXPECT_NE(ErrorOf("node: {queue_depth: 99999999999}\n").find("queue_depth"), std::string::npos);  // int overflow
    EXPECT_NE(ErrorOf("oracle: {seed: -1}\n").find("seed"), std::string::npos);
    EXPECT_NE(ErrorOf("oracle: {latency_s: 1e300}\n").find("latency_s"), std::string::npos);
    EXPECT_NE(ErrorOf("lift: {min_depth_m: 13}\n").find("must be > min_depth_m"), std::string::npos);
    EXPECT_NE(ErrorOf("detect: {min_confidence: .nan}\n").find("min_confidence"), std::string::npos);
    EXPECT_NE(ErrorOf("detect: {min_width_m: 3}\n").find("max_width_m"), std::string::npos);
    EXPECT_NE(ErrorOf("tracker: {confirm_hits: 1.5}\n").find("confirm_hits"), std::string::npos);
    EXPECT_NE(ErrorOf("faces: {detector: cnn}\n").find("must be ssd or hog"), std::string::npos);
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
