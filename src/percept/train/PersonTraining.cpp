#include "percept/train/PersonTraining.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/core/Error.hpp"
#include "percept/io/ImageIo.hpp"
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
};

bool Overlaps(const std::array<int, 4>& box, double x0, double y0, double x1, double y1) {
    if (box[0] < 0) return false;
    return !(x1 < box[0] || x0 > box[2] || y1 < box[1] || y0 > box[3]);
}

}  // namespace

PersonTrainingResult TrainPersonClassifier(const PersonTrainingConfig& config,
                                           const std::function<void(const std::string&)>& progress) {
    if (config.scenarios.empty()) PERCEPT_THROW("training needs at least one scenario");
    std::vector<Sample> samples;
    PersonTrainingResult result;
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
    // Real people-free images: their sliding person boxes are negatives.
    std::vector<std::vector<Eigen::Vector4d>> real_boxes;
    std::vector<ColorImage> real_images;
    for (const auto& file : config.real_negatives) {
        real_images.push_back(io::ReadColor(file));
        const ColorImage& im = real_images.back();
        real_boxes.push_back(detect::SlidingPersonBoxes(im.width(), im.height(), config.real_negative_heights));
        const auto& boxes = real_boxes.back();
        const detect::ByteImage view(im.data(), im.width(), im.height(), 3);
        const std::size_t n = std::min(boxes.size(), config.real_negatives_per_image);
        for (std::size_t i = 0; i < n; ++i)
            if (detect::HogSvmClassifier::Features(view, detect::WindowOfBox(boxes[i * boxes.size() / n]), hog)) {
                samples.push_back({hog, false});
                ++result.real_negatives;
            }
    }
    if (progress && !config.real_negatives.empty())
        progress(std::to_string(result.real_negatives) + " negatives from " + std::to_string(config.real_negatives.size()) +
                 " real images");
    // Held-out split (every k-th sample).
    std::vector<std::vector<float>> train_pos, train_neg;
    std::vector<const Sample*> test;
    const std::size_t every = config.holdout_fraction > 0 ? std::max<std::size_t>(2, std::size_t(std::lround(1.0 / config.holdout_fraction))) : 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        (s.person ? result.positives : result.negatives)++;
        if (every && i % every == every - 1)
            test.push_back(&s);
        else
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
        // One round of hard-negative mining over every sliding box of the real images.
        for (std::size_t r = 0; r < real_images.size(); ++r) {
            const ColorImage& im = real_images[r];
            const detect::ByteImage view(im.data(), im.width(), im.height(), 3);
            std::vector<std::pair<float, std::vector<float>>> hard;
            for (const auto& box : real_boxes[r]) {
                if (!detect::HogSvmClassifier::Features(view, detect::WindowOfBox(box), hog)) continue;
                const float score = std::inner_product(hog.begin(), hog.end(), svm.weights.begin(), 0.0f) - svm.bias;
                if (score > config.hard_negative_score) hard.emplace_back(score, hog);
            }
            std::sort(hard.begin(), hard.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
            hard.resize(std::min(hard.size(), config.hard_negatives_per_image));
            for (auto& h : hard) train_neg.push_back(std::move(h.second));
            result.hard_negatives += hard.size();
        }
        result.negatives += result.hard_negatives;
        if (progress)
            progress("hard-negative mining: " + std::to_string(result.hard_negatives) +
                     " real boxes scored above " + fmt::format("{:g}", config.hard_negative_score) + "; training again");
        if (result.hard_negatives > 0) svm = detect::TrainLinearSvm(train_pos, train_neg, config.c);
    }
    // dlib's f(x) = w.x - b; the classifier stores b with the same sign.
    std::string provenance = "percept train person-classifier: ";
    for (const auto& f : config.scenarios) provenance += f.stem().string() + " ";
    provenance += "(seed +" + std::to_string(config.seed_offset) + "), " + std::to_string(result.positives) +
                  " positives, " + std::to_string(result.negatives) + " negatives";
    if (!config.real_negatives.empty())
        provenance += " (" + std::to_string(result.real_negatives) + " from " + std::to_string(config.real_negatives.size()) +
                      " real people-free images, " + std::to_string(result.hard_negatives) + " of them mined)";
    provenance += ", C = " + std::to_string(config.c);
    result.classifier = std::make_shared<detect::HogSvmClassifier>(svm.weights, svm.bias,
                                                                   detect::ToString(config.image), provenance);
    for (const Sample* s : test) {
        const float score = std::inner_product(s->hog.begin(), s->hog.end(), svm.weights.begin(), 0.0f) - svm.bias;
        const bool says = score >= 0;
        if (s->person) (says ? result.test_tp : result.test_fn)++;
        else (says ? result.test_fp : result.test_tn)++;
    }
    return result;
}

}  // namespace percept::train
