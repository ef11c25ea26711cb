// percept pose: 2D body poses in photos (MoveNet, PoseNet or an OpenPose model), lifted to 3D when a
// registered depth image and its intrinsics are given; prints the people and draws them.
#include "Commands.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/pose/Draw.hpp"
#include "percept/pose/Lifting.hpp"
#include "percept/pose/MoveNet.hpp"
#include "percept/pose/OpenPose.hpp"
#include "percept/pose/PoseNet.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

struct Options {
    std::vector<std::string> images;
    std::vector<std::string> depths;
    std::string intrinsics, out = "out/pose", estimator = "movenet", model, prototxt;
    // The library's defaults, not copies of them.
    std::vector<int> input_sizes = pose::PoseNetConfig{}.input_sizes;
    int movenet_input_size = pose::MoveNetConfig{}.input_size;
    float threshold = -1;  // < 0: the estimator's default
    double depth_unit_m = 0.001, radius_px = pose::LiftConfig{}.radius_px;
    bool json = false, no_draw = false;
    int threads = 0;
};

std::unique_ptr<pose::PoseEstimator2D> MakeEstimator(const Options& o) {
    if (o.estimator == "openpose") {
        pose::OpenPoseConfig c;
        c.model = o.model;
        c.prototxt = o.prototxt;
        return std::make_unique<pose::OpenPoseEstimator>(c);
    }
    // The options both CNNs share.
    auto common = [&](auto& c) {
        if (!o.model.empty()) c.model = o.model;
        if (o.threshold >= 0) c.pose_score_threshold = o.threshold;
        c.threads = o.threads;
    };
    if (o.estimator == "movenet") {
        pose::MoveNetConfig c;
        common(c);
        c.input_size = o.movenet_input_size;
        return std::make_unique<pose::MoveNetEstimator>(c);
    }
    pose::PoseNetConfig c;
    common(c);
    c.input_sizes = o.input_sizes;
    return std::make_unique<pose::PoseNetEstimator>(c);
}

nlohmann::json JointsJson(const Skeleton2D& s, const Skeleton3D* s3) {
    nlohmann::json joints = nlohmann::json::object();
    for (int j = 0; j < kNumJoints; ++j) {
        const auto& jt = s.joints[j];
        if (!jt.valid) continue;
        nlohmann::json e = {{"x", jt.pixel.x()}, {"y", jt.pixel.y()}, {"score", jt.score}};
        if (s3 && s3->joints[j].valid) {
            const auto& p = s3->joints[j].position;
            e["xyz_m"] = {p.x(), p.y(), p.z()};
        }
        joints[std::string(JointName(static_cast<Joint>(j)))] = e;
    }
    return joints;
}

int Run(const Options& o) {
    if (!o.depths.empty() && o.depths.size() != o.images.size())
        PERCEPT_THROW("{} images but {} depth images: give one --depth per image", o.images.size(), o.depths.size());
    auto est = MakeEstimator(o);
    pose::LiftConfig lift;
    lift.radius_px = o.radius_px;
    if (!o.no_draw) fs::create_directories(o.out);
    nlohmann::json all = nlohmann::json::array();
    for (std::size_t i = 0; i < o.images.size(); ++i) {
        ColorImage img = io::ReadColor(o.images[i]);
        const auto t0 = std::chrono::steady_clock::now();
        const auto people = est->Estimate(img);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::vector<Skeleton3D> lifted;
        if (!o.depths.empty()) {
            const DepthImage depth = io::ReadImage16(o.depths[i]);
            Intrinsics K = io::ReadIntrinsics(o.intrinsics, {depth.width(), depth.height()});
            // Depth values in millimetres are what MedianDepth(uint16) expects; rescale others.
            DepthImageF metres(depth.width(), depth.height());
            for (std::size_t k = 0; k < depth.size(); ++k)
                metres.data()[k] = depth.data()[k] ? static_cast<float>(depth.data()[k] * o.depth_unit_m) : 0.f;
            const double sx = double(depth.width()) / img.width(), sy = double(depth.height()) / img.height();
            for (const auto& p : people)
                lifted.push_back(pose::LiftSkeleton(pose::ScalePixels(p, sx, sy), metres.View(), K, lift));
        }
        nlohmann::json entry = {{"image", o.images[i]}, {"width", img.width()}, {"height", img.height()},
                                {"estimator", est->Name()}, {"ms", ms}, {"people", nlohmann::json::array()}};
        if (!o.json)
            std::cout << fmt::format("{}: {} people ({}x{}, {} in {:.0f} ms)\n", o.images[i], people.size(),
                                     img.width(), img.height(), est->Name(), ms);
        for (std::size_t k = 0; k < people.size(); ++k) {
            const auto& p = people[k];
            const Skeleton3D* s3 = lifted.empty() ? nullptr : &lifted[k];
            entry["people"].push_back({{"score", p.score}, {"joints", JointsJson(p, s3)}});
            if (o.json) continue;
            double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
            for (const auto& j : p.joints)
                if (j.valid) x0 = std::min(x0, j.pixel.x()), y0 = std::min(y0, j.pixel.y()),
                             x1 = std::max(x1, j.pixel.x()), y1 = std::max(y1, j.pixel.y());
            std::string where;
            if (s3 && (*s3)[Joint::kChest].valid) {
                const auto& c = (*s3)[Joint::kChest].position;
                where = fmt::format(", chest at ({:.2f}, {:.2f}, {:.2f}) m, {} joints in 3D", c.x(), c.y(), c.z(), s3->CountValid());
            }
            std::cout << fmt::format("  person {}: score {:.2f}, {} joints, box ({:.0f}, {:.0f})-({:.0f}, {:.0f}){}\n", k,
                                     p.score, p.CountValid(), x0, y0, x1, y1, where);
        }
        if (!o.no_draw) {
            pose::DrawSkeletons(img, people);
            const fs::path out = fs::path(o.out) / (fs::path(o.images[i]).stem().string() + "-pose.png");
            io::WriteColor(out, img);
            entry["drawing"] = out.string();
            if (!o.json) std::cout << "  drawn: " << out.string() << "\n";
        }
        all.push_back(entry);
    }
    if (o.json) std::cout << all.dump(2) << "\n";
    return kOk;
}

}  // namespace

void AddPoseCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "pose", "Find the people in photos (2D body pose, COCO-17 joints) and draw them; with "
                "--depth and --intrinsics, lift each joint to 3D with the median depth around it.");
    cmd->add_option("images", o->images, "8-bit photos (JPEG, PNG)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--estimator", o->estimator,
                    "movenet (MoveNet MultiPose, fetched at setup; the best on real photos, docs/results-pose2d.md), "
                    "posenet (fetched at setup) or openpose (--model)")
        ->check(CLI::IsMember({"movenet", "posenet", "openpose"}))->capture_default_str();
    cmd->add_option("--model", o->model, "model file (default: human-models/movenet-multipose.json or "
                                         "human-models/posenet.json in the model folders)");
    cmd->add_option("--prototxt", o->prototxt, "Caffe network description of an OpenPose .caffemodel")
        ->check(CLI::ExistingFile);
    cmd->add_option("--input-size", o->input_sizes, "PoseNet input size(s), 16k+1; several = multi-scale")
        ->capture_default_str();
    cmd->add_option("--movenet-input-size", o->movenet_input_size, "MoveNet input's longer side, 32k")
        ->capture_default_str();
    cmd->add_option("--threshold", o->threshold, "pose score threshold (default: the estimator's, MoveNet " +
                                                     fmt::format("{}", pose::MoveNetConfig{}.pose_score_threshold) +
                                                     ", PoseNet 0.25)");
    cmd->add_option("--depth", o->depths, "16-bit depth image registered to each photo")->check(CLI::ExistingFile);
    cmd->add_option("--intrinsics", o->intrinsics, "intrinsics of the depth images (percept YAML, ROS "
                                                   "camera_info or PCL XML)")->check(CLI::ExistingFile);
    cmd->add_option("--depth-unit-m", o->depth_unit_m, "metres per depth count")->capture_default_str();
    cmd->add_option("--radius", o->radius_px, "depth median radius epsilon (depth pixels)")->capture_default_str();
    cmd->add_option("--out", o->out, "folder for the drawings")->capture_default_str();
    cmd->add_flag("--no-draw", o->no_draw, "do not write drawings");
    cmd->add_flag("--json", o->json, "print JSON instead of text");
    cmd->add_option("--threads", o->threads, "OpenCV threads for the whole process (0: all cores)")->capture_default_str();
    cmd->callback([&run, o] {
        if (!o->depths.empty() && o->intrinsics.empty()) throw CLI::ValidationError("--depth needs --intrinsics");
        if (o->estimator == "openpose" && o->model.empty())
            throw CLI::ValidationError("--estimator openpose needs --model (an OpenPose .caffemodel or .onnx)");
        run = [o] { return Run(*o); };
    });
}

}  // namespace percept::apps
