#include "percept/eval/PersonWindows.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Statistics.hpp"
#include "percept/eval/Keypoints2D.hpp"
#include "percept/io/ImageIo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace percept::eval {
namespace {

bool Contains(const Eigen::Vector4d& box, double x, double y) {
    return x >= box[0] && x <= box[0] + box[2] && y >= box[1] && y <= box[1] + box[3];
}

bool Labelled(const AnnotatedPerson& p, std::initializer_list<Joint> joints) {
    return std::any_of(joints.begin(), joints.end(), [&](Joint j) { return p.visibility[Index(j)] > 0; });
}

/// Person-shaped boxes on a grid over a width x height image, away from every `people` box.
void AddNegatives(const std::filesystem::path& image, int width, int height, const std::string& source,
                  const std::vector<Eigen::Vector4d>& people, const PersonWindowSelection& sel,
                  std::vector<LabelledWindow>& out) {
    std::vector<LabelledWindow> found;
    for (const Eigen::Vector4d& box :
         detect::SlidingPersonBoxes(width, height, sel.negative_heights, sel.aspect_of_negatives, sel.min_height_px)) {
        const double cx = box[0] + box[2] / 2, cy = box[1] + box[3] / 2;
        const bool clear = std::none_of(people.begin(), people.end(), [&](const Eigen::Vector4d& p) {
            return detect::BoxIou(box, p) > sel.max_negative_iou || Contains(p, cx, cy);
        });
        if (clear) found.push_back({image, source, box, false});
    }
    const std::size_t n = std::min(found.size(), sel.max_negatives_per_image);
    for (std::size_t i = 0; i < n; ++i) out.push_back(found[i * found.size() / n]);  // evenly spread
}

}  // namespace

std::vector<LabelledWindow> RealPersonWindows(const std::filesystem::path& pose2d_data,
                                              const std::vector<std::filesystem::path>& people_free,
                                              const PersonWindowSelection& sel) {
    std::vector<LabelledWindow> out;
    const auto sets = Pose2dSets(pose2d_data);
    if (sets.empty()) PERCEPT_THROW("{} holds no folder with a COCO-style .json annotation file", pose2d_data.string());
    for (const auto& [set, files] : sets)
        for (const auto& file : files)
            for (const AnnotatedImage& im : LoadKeypointAnnotations(file)) {
                std::vector<Eigen::Vector4d> boxes;
                for (const AnnotatedPerson& p : im.people) {
                    boxes.push_back(p.box);
                    const bool whole = Labelled(p, {Joint::kNose, Joint::kLeftEye, Joint::kRightEye, Joint::kLeftEar,
                                                    Joint::kRightEar}) &&
                                       Labelled(p, {Joint::kLeftAnkle, Joint::kRightAnkle});
                    if (whole && p.box[3] >= sel.min_height_px && p.box[2] > 0 && p.box[3] / p.box[2] >= sel.min_aspect)
                        out.push_back({im.file, "people", p.box, true});
                }
                AddNegatives(im.file, im.width, im.height, "background", boxes, sel, out);
            }
    for (const auto& file : people_free) {
        const ColorImage image = io::ReadColor(file);
        AddNegatives(file, image.width(), image.height(), "desk", {}, sel, out);
    }
    return out;
}

double ClassifierWindowScores::Accepted(const std::vector<float>& scores) const {
    if (scores.empty()) return 0.0;
    const auto n = std::count_if(scores.begin(), scores.end(), [&](float s) { return s >= threshold; });
    return double(n) / double(scores.size());
}

double ClassifierWindowScores::Auc() const {
    std::vector<float> negatives = desk;
    negatives.insert(negatives.end(), background.begin(), background.end());
    return RocAuc(people, negatives);
}

PersonWindowReport ScorePersonWindows(const std::vector<LabelledWindow>& windows,
                                      const std::vector<NamedClassifier>& classifiers) {
    PersonWindowReport r;
    r.windows = windows;
    for (const auto& c : classifiers) {
        PERCEPT_ENSURE(c.classifier != nullptr, "classifier {} is not loaded", c.name);
        r.classifiers.push_back({c.name, c.classifier->Describe(), c.threshold, {}, {}, {}});
    }
    std::map<std::filesystem::path, std::vector<std::size_t>> by_image;
    for (std::size_t i = 0; i < windows.size(); ++i) by_image[windows[i].image].push_back(i);
    r.images = by_image.size();
    for (const auto& [file, indices] : by_image) {
        const ColorImage image = io::ReadColor(file);
        const detect::ByteImage view(image.data(), image.width(), image.height(), 3);
        for (std::size_t i : indices) {
            const LabelledWindow& w = windows[i];
            for (std::size_t c = 0; c < classifiers.size(); ++c) {
                const float s = classifiers[c].classifier->Evaluate(view, detect::WindowOfBox(w.box));
                if (!std::isfinite(s)) continue;  // no height in the image: not scored
                auto& scores = r.classifiers[c];
                (w.person ? scores.people : w.source == "desk" ? scores.desk : scores.background).push_back(s);
            }
        }
    }
    return r;
}

std::string PersonWindowMarkdown(const PersonWindowReport& r) {
    std::size_t people = 0, desk = 0, background = 0;
    for (const auto& w : r.windows) (w.person ? people : w.source == "desk" ? desk : background)++;
    std::string md = fmt::format(
        "{} windows from {} real images: {} annotated people (whole, upright), {} from a scene without "
        "people, {} from the photos' backgrounds (away from every annotated person; a person left "
        "unannotated would count as a false acceptance).\n\n"
        "| classifier | threshold | people accepted | desk windows accepted | background windows accepted | "
        "ROC AUC | median score, people / negatives |\n|---|---|---|---|---|---|---|\n",
        r.windows.size(), r.images, people, desk, background);
    for (const auto& c : r.classifiers) {
        auto median = [](std::vector<float> v) { return v.empty() ? std::nanf("") : UpperMedianInPlace(v.begin(), v.end()); };
        std::vector<float> negatives = c.desk;
        negatives.insert(negatives.end(), c.background.begin(), c.background.end());
        md += fmt::format("| {} | {:g} | {:.0f} % ({} of {}) | {:.1f} % (of {}) | {:.1f} % (of {}) | {:.3f} | {:.2f} / {:.2f} |\n",
                          c.name, c.threshold, 100 * c.Accepted(c.people),
                          std::count_if(c.people.begin(), c.people.end(), [&](float s) { return s >= c.threshold; }),
                          c.people.size(), 100 * c.Accepted(c.desk), c.desk.size(), 100 * c.Accepted(c.background),
                          c.background.size(), c.Auc(), median(c.people), median(negatives));
    }
    return md;
}

}  // namespace percept::eval
