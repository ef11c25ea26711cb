#include "percept/train/BodyPartTraining.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Random.hpp"
#include "percept/fusion/BodyParts.hpp"
#include "percept/fusion/Joints.hpp"
#include "percept/sim/Scenario.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace percept::train {
namespace {

// The foreground box of a rendered image as a crop (everything outside it is far anyway).
fusion::DepthCrop Crop(const DepthImageF& depth, const LabelImage& labels, int x0, int y0, int x1, int y1, float fx, float fy) {
    fusion::DepthCrop c;
    c.x0 = x0, c.y0 = y0, c.fx = fx, c.fy = fy;
    const int w = x1 - x0 + 1, h = y1 - y0 + 1;
    c.depth.Resize(w, h);
    c.labels.Resize(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            c.depth(x, y) = depth(x0 + x, y0 + y);
            c.labels(x, y) = labels(x0 + x, y0 + y);
        }
    return c;
}

fusion::DepthCrop Flipped(const fusion::DepthCrop& in) {
    fusion::DepthCrop c = in;
    fusion::FlipHorizontal(c.depth);
    fusion::FlipHorizontal(c.labels);
    return c;
}

fusion::DepthCrop Mirrored(const fusion::DepthCrop& in) {
    fusion::DepthCrop c = in;
    const int w = in.depth.width();
    for (int y = 0; y < in.depth.height(); ++y)
        for (int x = 0; x < w; ++x) {
            c.depth(x, y) = in.depth(w - 1 - x, y);
            c.labels(x, y) = static_cast<std::uint8_t>(fusion::MirrorPart(in.labels(w - 1 - x, y)));
        }
    return c;
}

}  // namespace

std::vector<sim::SimFrame> RenderInstant(const sim::Simulator& sim, double t) {
    std::vector<sim::SimFrame> frames(sim.network().cameras.size());
    for (std::size_t c = 0; c < frames.size(); ++c) {
        const double rate = sim.network().cameras[c].rate_hz;
        sim.RenderInto(c, static_cast<std::int64_t>(std::lround(t * rate)), t, frames[c]);
    }
    return frames;
}

std::vector<LabelledView> TruthViews(const sim::Simulator& sim, const std::vector<sim::SimFrame>& frames, int min_pixels) {
    std::vector<LabelledView> out;
    const auto& people = sim.scenario().people;
    for (std::size_t c = 0; c < frames.size(); ++c) {
        const sim::SimFrame& f = frames[c];
        if (f.truth.person_ids.empty() || f.frame.depth.empty() || !f.frame.camera || !f.frame.camera->depth) continue;
        const Intrinsics& K = *f.frame.camera->depth;
        const double unit = f.frame.camera->depth_unit_m;
        std::vector<LabelledView> views(people.size());
        for (int y = 0; y < f.frame.depth.height(); ++y)
            for (int x = 0; x < f.frame.depth.width(); ++x) {
                const int p = f.truth.person_ids(x, y);
                const std::uint16_t d = f.frame.depth(x, y);
                if (p == 0 || p > static_cast<int>(people.size()) || d == 0) continue;
                LabelledView& v = views[static_cast<std::size_t>(p - 1)];
                const double z = d * unit;
                v.view.points_cam.push_back(K.Unproject({double(x), double(y)}, z).cast<float>());
                v.parts.push_back(f.truth.parts(x, y));
                if (v.box[2] < v.box[0]) v.box = {x, y, x, y};
                v.box = {std::min(v.box[0], x), std::min(v.box[1], y), std::max(v.box[2], x), std::max(v.box[3], y)};
            }
        for (std::size_t p = 0; p < views.size(); ++p) {
            LabelledView& v = views[p];
            if (static_cast<int>(v.parts.size()) < min_pixels) continue;
            v.camera = c;
            v.person_id = people[p].id;
            v.view.camera_id = f.frame.camera_id;
            v.view.T_world_cam = f.frame.T_world_cam;
            v.view.intrinsics = K;
            out.push_back(std::move(v));
        }
    }
    return out;
}

Eigen::Vector2d TruthFacing(const Skeleton3D& s) {
    const auto lateral = [&](Joint l, Joint r) -> std::optional<Eigen::Vector2d> {
        if (!s[l].valid || !s[r].valid) return std::nullopt;
        const Eigen::Vector2d d = (s[l].position - s[r].position).head<2>();
        if (d.norm() < 1e-6) return std::nullopt;
        return d.normalized();
    };
    auto left = lateral(Joint::kLeftHip, Joint::kRightHip);
    if (!left) left = lateral(Joint::kLeftShoulder, Joint::kRightShoulder);
    if (!left) return Eigen::Vector2d::UnitX();
    return Eigen::Vector2d(left->y(), -left->x());  // facing = left × up
}

BodyPartData MakeBodyPartData(const BodyPartDataConfig& c, const std::function<void(const std::string&)>& log) {
    PERCEPT_ENSURE(!c.scenarios.empty(), "no scenario to make body-part training data from");
    PERCEPT_ENSURE(c.step_s > 0, "step_s must be positive");
    BodyPartData data;
    std::array<std::array<double, 2>, kNumJoints> offset_sum{};
    // Truth − estimate of the joints from an image's true labels (zero offsets).
    const auto measure_offsets = [&](const fusion::VirtualImage& img, const Intrinsics& K, const Isometry3d& T_world_image,
                                     const Skeleton3D& truth) {
        const Skeleton3D est = fusion::EstimateJoints(img.depth, img.labels, nullptr, K, T_world_image, c.view.far_m);
        for (int j = 0; j < kNumJoints; ++j) {
            const auto& e = est.joints[static_cast<std::size_t>(j)];
            const auto& t = truth.joints[static_cast<std::size_t>(j)];
            if (!e.valid || !t.valid) continue;
            const Eigen::Vector3d d = t.position - e.position;
            if (d.norm() > 0.4) continue;  // a wrong blob, not a bias
            offset_sum[static_cast<std::size_t>(j)][0] += d.dot(fusion::HorizontalRay(T_world_image.translation(), e.position));
            offset_sum[static_cast<std::size_t>(j)][1] += d.z();
            ++data.offset_samples[static_cast<std::size_t>(j)];
        }
    };
    for (const auto& file : c.scenarios) {
        sim::Scenario scenario = sim::LoadScenario(file);
        scenario.seed += c.seed_offset;
        if (c.duration_s > 0) scenario.duration_s = c.duration_s;
        const sim::Simulator sim(scenario);
        Rng rng(SubSeed(scenario.seed, 0xb0d1));
        std::size_t before = data.train.size() + data.holdout.size();
        for (double t = 0.5 * c.step_s; t < scenario.duration_s; t += c.step_s) {
            const bool holdout = c.holdout_every > 0 && data.instants % static_cast<std::size_t>(c.holdout_every) == 0;
            ++data.instants;
            auto& dst = holdout ? data.holdout : data.train;
            const auto frames = RenderInstant(sim, t);
            const auto views = TruthViews(sim, frames, c.min_pixels);
            const GroundTruthFrame truth = sim.TruthAt(t);
            const auto add = [&](fusion::DepthCrop crop) {
                if (c.mirror) dst.push_back(Mirrored(crop));
                dst.push_back(std::move(crop));
            };
            fusion::VirtualImage img;
            if (c.single_view)
                for (const auto& v : views) {
                    fusion::VirtualViewConfig vc = c.view;
                    vc.hole_fill_px = 0;
                    fusion::RenderDepth(v.view.points_cam, v.parts, v.view.intrinsics, Isometry3d::Identity(), vc, img);
                    if (img.empty()) continue;
                    for (const auto& person : truth.people)
                        if (person.id == v.person_id && !holdout) measure_offsets(img, v.view.intrinsics, v.view.T_world_cam, person.skeleton);
                    fusion::DepthCrop crop = Crop(img.depth, img.labels, img.x0, img.y0, img.x1, img.y1,
                                                  float(v.view.intrinsics.fx()), float(v.view.intrinsics.fy()));
                    // A person seen from behind is flipped (labels kept) so that every image shows the
                    // person's left on the image's right, as a frontal view does.
                    for (const auto& person : truth.people)
                        if (person.id == v.person_id &&
                            fusion::SeenFromBehind(TruthFacing(person.skeleton), person.skeleton.MeanPosition().value_or(Eigen::Vector3d::Zero()),
                                                   v.view.T_world_cam.translation()))
                            crop = Flipped(crop);
                    add(std::move(crop));
                }
            if (!c.frontal) continue;
            for (const auto& person : truth.people) {
                std::vector<Eigen::Vector3f> world;
                std::vector<std::uint8_t> parts;
                const LabelledView* ref = nullptr;
                for (const auto& v : views) {
                    if (v.person_id != person.id) continue;
                    if (!ref) ref = &v;
                    for (std::size_t i = 0; i < v.parts.size(); ++i) {
                        world.push_back((v.view.T_world_cam * v.view.points_cam[i].cast<double>()).cast<float>());
                        parts.push_back(v.parts[i]);
                    }
                }
                if (!ref || person.fallen) continue;
                fusion::FacingHints hints;
                const double jitter = rng.Uniform(-c.yaw_jitter_deg, c.yaw_jitter_deg) * M_PI / 180.0;
                const Eigen::Vector2d f = TruthFacing(person.skeleton);
                hints.velocity = Eigen::Vector2d(std::cos(jitter) * f.x() - std::sin(jitter) * f.y(),
                                                 std::sin(jitter) * f.x() + std::cos(jitter) * f.y());
                hints.min_speed_mps = 0;
                auto frontal = fusion::FrontalTransform(world, hints, c.view);
                if (!frontal) continue;
                // The PCA axis decides the turn; the jittered truth only which way the person faces.
                fusion::VirtualViewConfig vc = c.view;
                vc.distance_m += rng.Uniform(-c.distance_jitter_m, c.distance_jitter_m);
                vc.height_m += rng.Uniform(-c.height_jitter_m, c.height_jitter_m);
                const Isometry3d T_world_vcam = frontal->T_frontal_world.inverse() * fusion::VirtualCameraPose(vc);
                const Intrinsics& K = ref->view.intrinsics;
                const Intrinsics pin(K.width(), K.height(), K.fx(), K.fy(), K.cx(), K.cy());
                fusion::RenderDepth(world, parts, pin, T_world_vcam.inverse(), vc, img);
                if (!img.empty() && !holdout) measure_offsets(img, pin, T_world_vcam, person.skeleton);
                if (!img.empty()) add(Crop(img.depth, img.labels, img.x0, img.y0, img.x1, img.y1, float(K.fx()), float(K.fy())));
            }
        }
        if (log)
            log(fmt::format("{}: {} images", scenario.name, data.train.size() + data.holdout.size() - before));
    }
    for (int j = 0; j < kNumJoints; ++j)
        if (const auto n = data.offset_samples[static_cast<std::size_t>(j)]; n > 0)
            for (int k = 0; k < 2; ++k)
                data.offsets[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] =
                    offset_sum[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] / static_cast<double>(n);
    return data;
}

double PartScores::PartAccuracy(int label) const {
    std::uint64_t n = 0;
    for (auto v : confusion[static_cast<std::size_t>(label)]) n += v;
    return n ? double(confusion[static_cast<std::size_t>(label)][static_cast<std::size_t>(label)]) / double(n)
             : std::numeric_limits<double>::quiet_NaN();
}

double PartScores::MeanPartAccuracy() const {
    double s = 0;
    int n = 0;
    for (int l = 1; l < fusion::kNumLabels; ++l) {
        const double a = PartAccuracy(l);
        if (std::isfinite(a)) s += a, ++n;
    }
    return n ? s / n : 0.0;
}

PartScores ScoreForest(const fusion::BodyPartForest& forest, std::span<const fusion::DepthCrop> images, int stride) {
    PartScores s;
    LabelImage predicted;
    for (const auto& im : images) {
        forest.Classify(im.depth, im.fx, im.fy, predicted, nullptr, stride);
        for (std::size_t i = 0; i < im.labels.size(); ++i) {
            const int t = im.labels.data()[i];
            const float d = im.depth.data()[i];
            if (t <= 0 || t >= fusion::kNumLabels || !(d > 0 && d < forest.far_m())) continue;
            const int p = predicted.data()[i];
            ++s.confusion[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)];
            ++s.pixels;
            s.correct += p == t;
        }
    }
    return s;
}

void WriteConfusionImage(const PartScores& s, const std::filesystem::path& png) {
    constexpr int kCell = 22, kLabelW = 130, kTop = 130;
    const int n = fusion::kNumParts;
    cv::Mat img(kTop + n * kCell + 10, kLabelW + n * kCell + 10, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int t = 1; t <= n; ++t) {
        std::uint64_t row = 0;
        for (int p = 0; p < fusion::kNumLabels; ++p) row += s.confusion[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)];
        const int y = kTop + (t - 1) * kCell;
        cv::putText(img, std::string(fusion::PartName(t)), {4, y + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
                    cv::LINE_AA);
        for (int p = 1; p <= n; ++p) {
            const double v = row ? double(s.confusion[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)]) / double(row) : 0.0;
            const int shade = static_cast<int>(std::lround(255 * (1 - v)));
            const cv::Rect cell(kLabelW + (p - 1) * kCell, y, kCell - 1, kCell - 1);
            cv::rectangle(img, cell, t == p ? cv::Scalar(shade, 255, shade) : cv::Scalar(shade, shade, 255), cv::FILLED);
            if (v >= 0.1)
                cv::putText(img, fmt::format("{:.0f}", 100 * v), {cell.x + 1, cell.y + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.3,
                            cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
        }
    }
    for (int p = 1; p <= n; ++p) {  // column names, rotated
        cv::Mat text(kCell, kTop - 4, CV_8UC3, cv::Scalar(255, 255, 255));
        cv::putText(text, std::string(fusion::PartName(p)), {2, 15}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
                    cv::LINE_AA);
        cv::Mat rotated;
        cv::rotate(text, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
        rotated.copyTo(img(cv::Rect(kLabelW + (p - 1) * kCell, 2, rotated.cols, rotated.rows)));
    }
    if (!cv::imwrite(png.string(), img)) PERCEPT_THROW("{}: cannot write the confusion image", png.string());
}

}  // namespace percept::train
