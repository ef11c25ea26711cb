#include "percept/train/PersonTraining.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/core/Error.hpp"
#include "percept/core/Statistics.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/Import.hpp"
#include "percept/sim/Simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace percept::train {
namespace {

struct Sample {
    std::vector<float> hog;
    bool person;
    bool holdout = false;  ///< a real sample kept out of training (calibration and report)
};

using Progress = std::function<void(const std::string&)>;

float Score(const detect::LinearSvm& svm, const std::vector<float>& hog) {
    return std::inner_product(hog.begin(), hog.end(), svm.weights.begin(), 0.0f) - svm.bias;
}

bool Overlaps(const std::array<int, 4>& box, double x0, double y0, double x1, double y1) {
    if (box[0] < 0) return false;
    return !(x1 < box[0] || x0 > box[2] || y1 < box[1] || y0 > box[3]);
}

ColorImage MirroredImage(const ColorImage& im) {
    ColorImage out(im.width(), im.height(), im.channels());
    const int c = im.channels();
    for (int y = 0; y < im.height(); ++y) {
        const std::uint8_t* src = im.Row(y);
        std::uint8_t* dst = out.Row(y);
        for (int x = 0; x < im.width(); ++x)
            for (int k = 0; k < c; ++k) dst[(im.width() - 1 - x) * c + k] = src[x * c + k];
    }
    return out;
}

/// The whole standing people of one real frame, as positives (and their mirrors).
void AddRealPositives(const ColorImage& im, const PersonTrainingConfig& config, bool holdout,
                      std::vector<Sample>& samples, PersonTrainingResult& result) {
    const std::vector<Skeleton2D> poses = config.real_pose(im);
    std::vector<std::optional<Eigen::Vector4d>> boxes;
    for (const Skeleton2D& pose : poses) boxes.push_back(detect::StandingBoxFromPose(pose));
    const double margin_x = 0.02 * im.width(), margin_y = 0.02 * im.height();
    std::vector<Eigen::Vector4d> kept;
    for (std::size_t i = 0; i < poses.size(); ++i) {
        if (!boxes[i] || poses[i].score < config.real_positive_min_score) continue;
        const Eigen::Vector4d& b = *boxes[i];
        if (b[3] < config.real_positive_min_height_px) continue;
        if (b[0] < -margin_x || b[1] < -margin_y || b[0] + b[2] > im.width() + margin_x ||
            b[1] + b[3] > im.height() + margin_y)
            continue;  // cut by the image border: not whole
        bool alone = true;
        for (std::size_t k = 0; k < poses.size() && alone; ++k)
            alone = k == i || !boxes[k] || detect::BoxIou(b, *boxes[k]) <= 0.3;
        if (alone) kept.push_back(b);
    }
    if (kept.empty()) return;
    std::vector<float> hog;
    const detect::ByteImage view(im.data(), im.width(), im.height(), im.channels());
    for (const auto& b : kept)
        if (detect::HogSvmClassifier::Features(view, detect::WindowOfBox(b), hog)) {
            samples.push_back({hog, true, holdout});
            ++result.real_positives;
        }
    if (!config.mirror_real_positives) return;
    const ColorImage mirrored = MirroredImage(im);
    const detect::ByteImage mview(mirrored.data(), mirrored.width(), mirrored.height(), mirrored.channels());
    for (Eigen::Vector4d b : kept) {
        b[0] = im.width() - b[0] - b[2];
        if (detect::HogSvmClassifier::Features(mview, detect::WindowOfBox(b), hog)) {
            samples.push_back({hog, true, holdout});
            ++result.real_positives;
        }
    }
}

/// The detector's candidates on rendered frames, labelled by the ground truth, and random
/// background windows.
void CollectRenderedSamples(const PersonTrainingConfig& config, std::vector<Sample>& samples,
                            PersonTrainingResult& result, const Progress& progress) {
    std::mt19937 rng(12345);
    std::vector<float> hog;
    for (const auto& file : config.scenarios) {
        sim::Scenario scenario = sim::LoadScenario(file);
        scenario.seed += config.seed_offset;
        if (config.duration_s > 0) scenario.duration_s = config.duration_s;
        sim::Simulator sim(std::move(scenario), sim::SimOptions{.labels = false});
        const auto& net = sim.network();
        std::size_t pos0 = 0, neg0 = 0;
        for (const auto& s : samples) (s.person ? pos0 : neg0)++;
        for (std::size_t c = 0; c < net.cameras.size(); ++c) {
            const CameraInfo& cam = net.cameras[c];
            if (!cam.has_depth || !cam.depth) continue;
            const bool kind_ok = config.image == detect::ImageKind::kColor ? cam.has_color : cam.has_ir;
            if (!kind_ok) continue;
            cloud::CloudConfig cc;
            cc.depth_unit_m = cam.depth_unit_m;
            cloud::CloudGenerator gen(*cam.depth, cc);
            detect::PeopleDetector detector(*cam.depth, config.detector);
            PointCloud pc;
            Image<std::uint8_t> buffer;
            const std::int64_t frames = static_cast<std::int64_t>(sim.scenario().duration_s / config.step_s);
            for (std::int64_t f = 0; f < frames; ++f) {
                const double t = (static_cast<double>(f) + 0.5) * config.step_s;
                const std::int64_t index = static_cast<std::int64_t>(std::llround(t * cam.rate_hz));
                const sim::SimFrame sf = sim.Render(c, index, t);
                if (sf.frame.depth.empty()) continue;
                ++result.frames;
                gen.Process(sf.frame.depth, nullptr, nullptr, pc);
                detect::ByteImage image;
                if (detect::ClassifierImage(sf.frame, config.image, buffer, image) != config.image) continue;
                // Without a classifier the detector accepts every candidate; with the image it
                // gives their windows in its pixels.
                const auto det = detector.Detect(pc, &image, detect::Plane::FromCalibration(sf.frame.T_world_cam));
                const GroundTruthFrame truth = sim.TruthAt(t);
                const double sx = double(image.width()) / cam.depth->width();
                const double sy = double(image.height()) / cam.depth->height();
                for (const auto& cand : det.candidates) {
                    const Eigen::Vector3d top_w = sf.frame.T_world_cam * cand.detection.top_cam;
                    double best = 1e9;
                    bool seen = false;
                    for (const auto& p : truth.people) {
                        const double dist = (p.position.head<2>() - top_w.head<2>()).norm();
                        if (dist < best) {
                            best = dist;
                            seen = false;
                            for (const auto& pp : sf.truth.people)
                                if (pp.id == p.id && pp.pixels > 300 && !pp.fallen) seen = true;
                        }
                    }
                    bool person;
                    if (best < config.match_m && seen)
                        person = true;
                    else if (best > config.ambiguous_m)
                        person = false;
                    else
                        continue;
                    if (detect::HogSvmClassifier::Features(image, cand.window, hog)) samples.push_back({hog, person});
                }
                // Background windows of person-like size away from everyone.
                std::uniform_real_distribution<double> ux(0, image.width()), uy(0, image.height()),
                    uh(image.height() * 0.15, image.height() * 0.8);
                for (int k = 0, tries = 0; k < config.random_negatives_per_frame && tries < 50; ++tries) {
                    const double h = uh(rng), cx = ux(rng), cy = uy(rng);
                    const double x0 = (cx - h / 3) / sx, x1 = (cx + h / 3) / sx, y0 = (cy - h / 1.5) / sy,
                                 y1 = (cy + h / 1.5) / sy;
                    bool clear = true;
                    for (const auto& pp : sf.truth.people) clear = clear && !Overlaps(pp.bbox, x0, y0, x1, y1);
                    if (!clear) continue;
                    detect::PersonWindow w;
                    w.top = {cx, cy - h / 2};
                    w.bottom = {cx, cy + h / 2};
                    w.centre = {cx, cy};
                    if (detect::HogSvmClassifier::Features(image, w, hog)) samples.push_back({hog, false});
                    ++k;
                }
            }
        }
        std::size_t pos = 0, neg = 0;
        for (const auto& s : samples) (s.person ? pos : neg)++;
        if (progress)
            progress(sim.scenario().name + ": " + std::to_string(pos - pos0) + " positives, " +
                     std::to_string(neg - neg0) + " negatives");
    }
}

/// The held-out real samples: every kRealHoldoutEvery-th block of kVideoBlock video frames,
/// every kRealHoldoutEvery-th image of a folder and of the negatives' list.
constexpr std::size_t kRealHoldoutEvery = 5;
constexpr std::size_t kVideoBlock = 50;

void CollectRealPositives(const PersonTrainingConfig& config, std::vector<Sample>& samples,
                          PersonTrainingResult& result, const Progress& progress) {
    if (!config.real_positives.empty() && !config.real_pose)
        PERCEPT_THROW("real positives need a pose estimator to find the people in them");
    for (const auto& path : config.real_positives) {
        io::ColorFrames frames(path);
        const std::size_t before = result.real_positives;
        const std::size_t step = static_cast<std::size_t>(std::max(1, config.real_positive_frame_step));
        while (auto im = frames.Next()) {
            const std::size_t index = frames.position() - 1;
            if (frames.is_video() && index % step != 0) continue;  // every step-th video frame
            const std::size_t unit = frames.is_video() ? index / kVideoBlock : index;
            const bool several = frames.is_video() || frames.count_hint() > 1;  // a single photo always trains
            const bool holdout = several && unit % kRealHoldoutEvery == kRealHoldoutEvery - 1;
            ++result.real_positive_frames;
            AddRealPositives(*im, config, holdout, samples, result);
        }
        if (progress)
            progress(path.filename().string() + ": " + std::to_string(result.real_positives - before) +
                     " real positives (mirrors included)");
    }
}

struct RealNegativeImage {
    ColorImage image;
    std::vector<Eigen::Vector4d> boxes;
    bool holdout = false;
};

std::vector<RealNegativeImage> CollectRealNegatives(const PersonTrainingConfig& config, std::vector<Sample>& samples,
                                                    PersonTrainingResult& result, const Progress& progress) {
    std::vector<RealNegativeImage> images;
    std::vector<float> hog;
    for (std::size_t f = 0; f < config.real_negatives.size(); ++f) {
        RealNegativeImage r;
        r.image = io::ReadColor(config.real_negatives[f]);
        r.boxes = detect::SlidingPersonBoxes(r.image.width(), r.image.height(), config.real_negative_heights);
        r.holdout = f % kRealHoldoutEvery == kRealHoldoutEvery - 1;
        const detect::ByteImage view(r.image.data(), r.image.width(), r.image.height(), 3);
        const std::size_t n = std::min(r.boxes.size(), config.real_negatives_per_image);
        for (std::size_t i = 0; i < n; ++i)
            if (detect::HogSvmClassifier::Features(view, detect::WindowOfBox(r.boxes[i * r.boxes.size() / n]), hog)) {
                samples.push_back({hog, false, r.holdout});
                ++result.real_negatives;
            }
        images.push_back(std::move(r));
    }
    if (progress && !config.real_negatives.empty())
        progress(std::to_string(result.real_negatives) + " negatives from " +
                 std::to_string(config.real_negatives.size()) + " real images");
    return images;
}

/// One round of hard-negative mining over every sliding box of the training real negatives:
/// the boxes scoring above the bound join the negatives. Returns how many did.
std::size_t MineHardNegatives(const PersonTrainingConfig& config, const std::vector<RealNegativeImage>& images,
                              const detect::LinearSvm& svm, std::vector<std::vector<float>>& train_neg) {
    std::size_t added = 0;
    std::vector<float> hog;
    for (const RealNegativeImage& r : images) {
        if (r.holdout) continue;
        const detect::ByteImage view(r.image.data(), r.image.width(), r.image.height(), 3);
        std::vector<std::pair<float, std::vector<float>>> hard;
        for (const auto& box : r.boxes) {
            if (!detect::HogSvmClassifier::Features(view, detect::WindowOfBox(box), hog)) continue;
            const float score = Score(svm, hog);
            if (score > config.hard_negative_score) hard.emplace_back(score, hog);
        }
        std::sort(hard.begin(), hard.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        hard.resize(std::min(hard.size(), config.hard_negatives_per_image));
        for (auto& h : hard) train_neg.push_back(std::move(h.second));
        added += hard.size();
    }
    return added;
}

}  // namespace

std::pair<float, double> EqualErrorThreshold(std::vector<float> pos, std::vector<float> neg) {
    PERCEPT_ENSURE(!pos.empty() && !neg.empty(), "the equal error rate needs positive and negative scores");
    std::sort(pos.begin(), pos.end());
    std::sort(neg.begin(), neg.end());
    std::vector<float> candidates = pos;
    candidates.insert(candidates.end(), neg.begin(), neg.end());
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::size_t best = 0;
    double best_gap = 2, best_rate = 1;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const float t = candidates[i];
        const double miss = double(std::lower_bound(pos.begin(), pos.end(), t) - pos.begin()) / double(pos.size());
        const double fa = double(neg.end() - std::lower_bound(neg.begin(), neg.end(), t)) / double(neg.size());
        if (std::abs(miss - fa) < best_gap - 1e-12) {
            best_gap = std::abs(miss - fa);
            best = i;
            best_rate = 0.5 * (miss + fa);
        }
    }
    const float t = best > 0 ? 0.5f * (candidates[best] + candidates[best - 1]) : candidates[best];
    return {t, best_rate};
}

PersonTrainingResult TrainPersonClassifier(const PersonTrainingConfig& config,
                                           const std::function<void(const std::string&)>& progress) {
    if (config.scenarios.empty()) PERCEPT_THROW("training needs at least one scenario");
    std::vector<Sample> samples;
    PersonTrainingResult result;
    CollectRenderedSamples(config, samples, result, progress);
    const std::size_t rendered = samples.size();
    CollectRealPositives(config, samples, result, progress);
    const std::vector<RealNegativeImage> real_images = CollectRealNegatives(config, samples, result, progress);
    // Held-out split (every k-th sample).
    std::vector<std::vector<float>> train_pos, train_neg;
    std::vector<const Sample*> test, real_holdout;
    const std::size_t every = config.holdout_fraction > 0 ? std::max<std::size_t>(2, std::size_t(std::lround(1.0 / config.holdout_fraction))) : 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        (s.person ? result.positives : result.negatives)++;
        if (s.holdout)
            real_holdout.push_back(&s);
        else if (every && i < rendered && i % every == every - 1)  // the rendered held-out fifth
            test.push_back(&s);
        else
            for (int k = 0; k < (s.person && i >= rendered ? config.real_positive_copies : 1); ++k)
                (s.person ? train_pos : train_neg).push_back(s.hog);
    }
    if (train_pos.empty() || train_neg.empty())
        PERCEPT_THROW("training found {} positive and {} negative samples: need both (is the image kind '{}' in "
                      "these scenarios?)",
                      result.positives, result.negatives, detect::ToString(config.image));
    if (progress)
        progress("training a linear SVM on " + std::to_string(train_pos.size()) + " + " +
                 std::to_string(train_neg.size()) + " samples");
    detect::LinearSvm svm = detect::TrainLinearSvm(train_pos, train_neg, config.c);
    if (!real_images.empty() && std::isfinite(config.hard_negative_score)) {
        result.hard_negatives = MineHardNegatives(config, real_images, svm, train_neg);
        result.negatives += result.hard_negatives;
        if (progress)
            progress("hard-negative mining: " + std::to_string(result.hard_negatives) + " real boxes scored above " +
                     fmt::format("{:g}", config.hard_negative_score) + "; training again");
        if (result.hard_negatives > 0) svm = detect::TrainLinearSvm(train_pos, train_neg, config.c);
    }
    // The held-out real samples: their equal-error score becomes the classifier's 0.
    std::vector<float> real_pos, real_neg;
    for (const Sample* s : real_holdout) (s->person ? real_pos : real_neg).push_back(Score(svm, s->hog));
    result.real_holdout_positives = real_pos.size();
    result.real_holdout_negatives = real_neg.size();
    if (!real_pos.empty() && !real_neg.empty()) {
        const auto [t, rate] = EqualErrorThreshold(real_pos, real_neg);
        result.real_equal_error_rate = rate;
        result.real_holdout_auc = RocAuc(real_pos, real_neg);
        if (config.calibrate_on_real) {
            result.bias_shift = t;
            svm.bias += t;
        }
        if (progress)
            progress(fmt::format("held-out real samples ({} people, {} non-people): ROC AUC {:.3f}, equal error rate "
                                 "{:.3f} at score {:+.3f}{}",
                                 real_pos.size(), real_neg.size(), result.real_holdout_auc, rate, t,
                                 config.calibrate_on_real ? ", made the classifier's 0" : ""));
    }
    // dlib's f(x) = w.x - b; the classifier stores b with the same sign.
    std::string provenance = "percept train person-classifier: ";
    for (const auto& f : config.scenarios) provenance += f.stem().string() + " ";
    provenance += "(seed +" + std::to_string(config.seed_offset) + "), " + std::to_string(result.positives) +
                  " positives, " + std::to_string(result.negatives) + " negatives";
    if (!config.real_positives.empty())
        provenance += " (" + std::to_string(result.real_positives) + " from " +
                      std::to_string(config.real_positives.size()) + " real photo or video sources)";
    if (!config.real_negatives.empty())
        provenance += " (" + std::to_string(result.real_negatives) + " from " + std::to_string(config.real_negatives.size()) +
                      " real people-free images, " + std::to_string(result.hard_negatives) + " of them mined)";
    provenance += ", C = " + std::to_string(config.c);
    if (result.bias_shift != 0)
        provenance += fmt::format(", 0 at the equal error rate ({:.3f}) of {} held-out real people and {} non-people",
                                  result.real_equal_error_rate, result.real_holdout_positives,
                                  result.real_holdout_negatives);
    result.classifier = std::make_shared<detect::HogSvmClassifier>(svm.weights, svm.bias,
                                                                   detect::ToString(config.image), provenance);
    for (const Sample* s : test) {
        const bool says = Score(svm, s->hog) >= 0;
        if (s->person) (says ? result.test_tp : result.test_fn)++;
        else (says ? result.test_fp : result.test_tn)++;
    }
    return result;
}

}  // namespace percept::train
