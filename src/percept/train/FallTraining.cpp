#include "percept/train/FallTraining.hpp"

#include "percept/core/Error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <random>

namespace percept::train {
namespace {

// 1 person, 0 not, -1 ambiguous: by the share of the points that belong to one lying person.
int ClusterLabel(const FallFrame& f, const std::vector<std::size_t>& points) {
    const auto [person, frac] = MajorityPerson(f, points);
    if (person >= 0 && frac >= 0.5) return 1;
    return frac <= 0.2 ? 0 : -1;
}

template <std::size_t N>
bool Finite(const std::array<float, N>& f) {
    return std::all_of(f.begin(), f.end(), [](float v) { return std::isfinite(v); });
}

fall::TrainingSet Subsample(const fall::TrainingSet& all, std::size_t max_pos, double neg_ratio, std::uint32_t seed) {
    std::vector<std::size_t> pos, neg;
    for (std::size_t i = 0; i < all.size(); ++i) (all.y[i] ? pos : neg).push_back(i);
    std::mt19937 rng(seed);
    std::shuffle(pos.begin(), pos.end(), rng);
    std::shuffle(neg.begin(), neg.end(), rng);
    pos.resize(std::min(pos.size(), max_pos));
    neg.resize(std::min(neg.size(), static_cast<std::size_t>(neg_ratio * double(pos.size()))));
    fall::TrainingSet out;
    out.features = all.features;
    for (const auto* v : {&pos, &neg})
        for (std::size_t i : *v)
            out.Add(std::span<const float>(all.x.data() + i * all.features, static_cast<std::size_t>(all.features)),
                    all.y[i] == 1);
    return out;
}

// The labelled patches of the frames `use` accepts.
template <typename Use>
fall::TrainingSet LabelledPatches(const std::vector<FallFrame>& frames, Use use) {
    fall::TrainingSet set;
    set.features = fall::kPatchFeatureCount;
    for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        if (!use(fi)) continue;
        const FallFrame& f = frames[fi];
        for (std::size_t i = 0; i < f.segmented.patches.size(); ++i)
            if (f.patch_label[i] >= 0 && Finite(f.segmented.patches[i].features))
                set.Add(f.segmented.patches[i].features, f.patch_label[i] == 1);
    }
    return set;
}

}  // namespace

std::vector<Eigen::Vector3f> StandUp(std::span<const Eigen::Vector3f> body, bool other_end, double roi_height_m) {
    std::vector<Eigen::Vector3f> standing;
    if (body.empty()) return standing;
    const fall::Obb box = fall::FloorAlignedObb(body);
    const Eigen::Vector2d dir(std::cos(box.yaw), std::sin(box.yaw));
    const Eigen::Vector2d side(-dir.y(), dir.x());
    for (const auto& p : body) {
        const Eigen::Vector2d d = p.head<2>().cast<double>() - box.center.head<2>();
        const double along = (other_end ? -1.0 : 1.0) * d.dot(dir) + box.size.x() / 2;  // 0 at the end down
        const Eigen::Vector3f q(static_cast<float>(box.center.x() + p.z() - box.size.z() / 2),
                                static_cast<float>(box.center.y() + d.dot(side)), static_cast<float>(along));
        if (q.z() <= roi_height_m && q.z() > 0.03f) standing.push_back(q);
    }
    return standing;
}

std::vector<std::size_t> CandidatePoints(const fall::FallResult& r, const fall::FallCandidate& c) {
    std::vector<std::size_t> pts;
    for (int pi : c.patches)
        for (std::size_t k = r.patches[pi].begin; k < r.patches[pi].end; ++k) pts.push_back(k);
    return pts;
}

FallModels TrainFallModels(const std::vector<FallFrame>& frames, const FallTrainingConfig& config,
                           FallTrainingStats* stats, const std::function<void(const std::string&)>& progress) {
    PERCEPT_ENSURE(!frames.empty(), "fall training needs frames");
    FallTrainingStats st;
    st.frames = frames.size();
    const fall::TrainingSet patches = LabelledPatches(frames, [](std::size_t) { return true; });
    st.patches_pos = patches.Positives();
    st.patches_neg = patches.size() - st.patches_pos;
    const fall::TrainingSet patch_set =
        Subsample(patches, config.max_positive_patches, config.negatives_per_positive, config.seed);
    if (progress)
        progress(fmt::format("classifier 1: {} positive, {} negative patches ({} used){}", st.patches_pos,
                             st.patches_neg, patch_set.size(),
                             config.patch_svm.grid_search ? ", grid search with 10-fold cross-validation" : ""));
    FallModels models;
    models.patch = std::make_shared<fall::FallModel>(fall::FallModel::TrainSvm(fall::ModelKind::kPatch, patch_set, config.patch_svm));
    if (progress) progress(fmt::format("classifier 1: C = {}, gamma = {}", models.patch->c(), models.patch->gamma()));

    // Classifier 2 learns from the clusters classifier 1 makes, on frames that classifier 1 has
    // not seen (two folds by scene, each classified by a classifier 1 trained on the other fold
    // with the C and gamma chosen above): on its own training frames classifier 1 is cleaner
    // than on new rooms, and classifier 2 would learn clusters it never meets.
    std::vector<int> fold(frames.size());
    std::map<std::string, int> scene_order;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const std::string scene = frames[i].scene.substr(0, frames[i].scene.find('/'));
        const int ordinal = scene_order.emplace(scene, static_cast<int>(scene_order.size())).first->second;
        fold[i] = ordinal % 2;
    }
    std::array<std::shared_ptr<fall::FallModel>, 2> fold_model;
    for (int k = 0; k < 2; ++k) {
        const fall::TrainingSet part = LabelledPatches(frames, [&](std::size_t fi) { return fold[fi] != k; });
        fall::SvmParams fixed = config.patch_svm;
        fixed.grid_search = false;
        fixed.c = models.patch->c();
        fixed.gamma = models.patch->gamma();
        const std::size_t pos = part.Positives();
        fold_model[k] = pos > 0 && pos < part.size()
                            ? std::make_shared<fall::FallModel>(fall::FallModel::TrainSvm(
                                  fall::ModelKind::kPatch,
                                  Subsample(part, config.max_positive_patches, config.negatives_per_positive, config.seed + 1 + k),
                                  fixed))
                            : models.patch;  // one fold holds a class alone: fall back to the full model
    }

    std::array<fall::FallDetector, 2> detectors{fall::FallDetector(config.detector, fold_model[0], nullptr),
                                                fall::FallDetector(config.detector, fold_model[1], nullptr)};
    fall::TrainingSet clusters, boxes;
    std::size_t predicted_pos = 0, dropped = 0;
    clusters.features = fall::kClusterFeatureCount;
    boxes.features = fall::kBaselineFeatureCount;
    for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        const FallFrame& f = frames[fi];
        fall::FallResult r = f.segmented;
        detectors[static_cast<std::size_t>(fold[fi])].Classify(r);
        for (const auto& p : r.patches) predicted_pos += p.positive;
        dropped += r.dropped_dense_negative;
        for (const auto& c : r.candidates) {
            const std::vector<std::size_t> idx = CandidatePoints(r, c);
            const int label = ClusterLabel(f, idx);
            if (label >= 0 && Finite(c.features)) clusters.Add(c.features, label == 1);
            if (label != 1 || !config.standing_negatives) continue;
            std::vector<Eigen::Vector3f> body;
            body.reserve(idx.size());
            for (std::size_t k : idx) body.push_back(r.points[k]);
            auto& det = detectors[static_cast<std::size_t>(fold[fi])];
            for (bool other_end : {false, true}) {
                fall::FallResult s = det.SegmentPoints(StandUp(body, other_end, config.detector.roi_height_m));
                det.Classify(s);
                for (const auto& sc : s.candidates)
                    if (Finite(sc.features)) clusters.Add(sc.features, false), ++st.clusters_standing;
            }
        }
        for (const auto& b : fall::BaselineDetect(f.segmented, config.baseline, nullptr)) {
            const int label = ClusterLabel(f, b.points);
            if (label >= 0 && Finite(b.features)) boxes.Add(b.features, label == 1);
        }
    }
    st.clusters_pos = clusters.Positives();
    st.clusters_neg = clusters.size() - st.clusters_pos;
    st.baseline_pos = boxes.Positives();
    st.baseline_neg = boxes.size() - st.baseline_pos;
    if (progress)
        progress(fmt::format("classifier 2: {} positive, {} negative clusters ({} of them lying people stood up; {} "
                             "patches classified positive, {} clusters dense in negatives dropped)",
                             st.clusters_pos, st.clusters_neg, st.clusters_standing, predicted_pos, dropped));
    models.cluster =
        std::make_shared<fall::FallModel>(fall::FallModel::TrainSvm(fall::ModelKind::kCluster, clusters, config.cluster_svm));
    if (progress) progress(fmt::format("classifier 2: C = {}, gamma = {}", models.cluster->c(), models.cluster->gamma()));
    if (progress) progress(fmt::format("baseline forest: {} positive, {} negative clusters", st.baseline_pos, st.baseline_neg));
    models.baseline = std::make_shared<fall::FallModel>(fall::FallModel::TrainForest(boxes, config.forest));
    if (stats) *stats = st;
    return models;
}

}  // namespace percept::train
