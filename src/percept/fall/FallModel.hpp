#pragma once
/// The classifiers of the fallen-person detector (seed thesis Sec. 6.2.1): an RBF-kernel SVM on
/// patch features (classifier 1), one on cluster features (classifier 2), and the random forest
/// of baseline B. OpenCV's ml module does the learning (its SVM is LIBSVM's algorithm); features
/// are standardized (zero mean, unit variance on the training set) before the kernel, and the
/// scaling is stored with the model.
///
/// File format: an OpenCV FileStorage YAML with `percept_fall_model: 1`, `kind` (patch, cluster
/// or baseline), `features`, `mean`, `scale`, `sign` and the OpenCV model under `model`.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace cv {
class FileStorage;  // OpenCV's, used only in FallModel.cpp
}

namespace percept::fall {

enum class ModelKind { kPatch, kCluster, kBaseline };
std::string ToString(ModelKind kind);
/// The feature count each kind expects (16, 9, 3).
int FeatureCount(ModelKind kind);

/// Samples: row-major, `features` columns; labels 1 (person) or 0.
struct TrainingSet {
    int features = 0;
    std::vector<float> x;
    std::vector<int> y;
    std::size_t size() const { return y.size(); }
    void Add(std::span<const float> row, bool positive);
    std::size_t Positives() const;
};

struct SvmParams {
    double c = 62.5;       ///< misclassification cost
    double gamma = 0.51;   ///< RBF bandwidth
    /// Grid search with k-fold cross-validation (Sec. 6.3.1): C in [0.1, 500] with logarithmic
    /// step 5, gamma in [1e-5, 0.6] with step 15 (OpenCV ParamGrid semantics: min, min*step, ...
    /// while below max).
    bool grid_search = true;
    int k_fold = 10;
    double c_min = 0.1, c_max = 500, c_step = 5;
    double gamma_min = 1e-5, gamma_max = 0.6, gamma_step = 15;
    /// Weight of the positive class (1: none); > 1 favours recall.
    double positive_weight = 1.0;
};

struct ForestParams {
    int max_depth = 8;
    int min_samples = 5;
    int trees = 50;
};

class FallModel {
public:
    ~FallModel();
    FallModel(FallModel&&) noexcept;
    FallModel& operator=(FallModel&&) noexcept;

    /// RBF SVM (kinds kPatch, kCluster). Throws percept::Error when the set is empty, holds
    /// one class only or has the wrong feature count.
    static FallModel TrainSvm(ModelKind kind, const TrainingSet& set, const SvmParams& params);
    /// Random forest (kind kBaseline).
    static FallModel TrainForest(const TrainingSet& set, const ForestParams& params);

    /// Throws percept::Error naming the file for a missing, unreadable, truncated or malformed
    /// file, or a model of another kind than `expected`.
    static FallModel Load(const std::filesystem::path& file, ModelKind expected);
    void Save(const std::filesystem::path& file) const;

    /// Signed score: > 0 means person. For SVMs the distance to the separating hyperplane in
    /// the standardized feature space; for the forest the vote margin in [-1, 1]. `features`
    /// must have FeatureCount(kind()) values; non-finite features give -inf (not a person).
    /// Score reuses a buffer of the model: one thread at a time; ScoreBatch is thread-safe.
    float Score(std::span<const float> features) const;
    /// Scores of `rows` samples stored row-major (FeatureCount(kind()) floats each) in one call
    /// (much cheaper per sample than Score). Non-finite rows score -inf.
    void ScoreBatch(std::span<const float> rows, std::span<float> scores) const;

    ModelKind kind() const { return kind_; }
    /// C and gamma the model was trained with (after grid search); 0 for the forest.
    double c() const { return c_; }
    double gamma() const { return gamma_; }
    const std::string& provenance() const { return provenance_; }
    void set_provenance(std::string p) { provenance_ = std::move(p); }

    struct Impl;

private:
    FallModel(ModelKind kind, std::unique_ptr<Impl> impl);
    /// The model in an opened file (Load catches what OpenCV throws on malformed nodes).
    static FallModel ReadOpened(const cv::FileStorage& fs, const std::string& name, ModelKind expected);
    ModelKind kind_;
    std::unique_ptr<Impl> impl_;
    double c_ = 0, gamma_ = 0;
    std::string provenance_;
};

}  // namespace percept::fall
