#include "percept/fall/FallModel.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Limits.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

namespace percept::fall {

std::string ToString(ModelKind kind) {
    switch (kind) {
        case ModelKind::kPatch: return "patch";
        case ModelKind::kCluster: return "cluster";
        case ModelKind::kBaseline: return "baseline";
    }
    return "?";
}

int FeatureCount(ModelKind kind) {
    switch (kind) {
        case ModelKind::kPatch: return 16;
        case ModelKind::kCluster: return 9;
        case ModelKind::kBaseline: return 3;
    }
    return 0;
}

void TrainingSet::Add(std::span<const float> row, bool positive) {
    PERCEPT_ENSURE(static_cast<int>(row.size()) == features, "a sample has {} features, the set {}", row.size(),
                   features);
    x.insert(x.end(), row.begin(), row.end());
    y.push_back(positive ? 1 : 0);
}

std::size_t TrainingSet::Positives() const {
    return static_cast<std::size_t>(std::count(y.begin(), y.end(), 1));
}

struct FallModel::Impl {
    std::vector<float> mean, scale;
    float sign = 1;  // SVM: raw output times sign is > 0 for persons
    cv::Ptr<cv::ml::SVM> svm;
    cv::Ptr<cv::ml::RTrees> forest;
    mutable std::vector<float> row;
    // The trained SVM's decision function, evaluated with Eigen for batches: f(x) =
    // sum_i alpha_i exp(-gamma |x - sv_i|^2) - rho (the value OpenCV's RAW_OUTPUT gives).
    Eigen::MatrixXf sv;  // support vectors, one per row
    Eigen::VectorXf alpha, sv_norm2;
    float rho = 0, gamma = 0;
    // Throws percept::Error (the caller names the file) for a decision function whose indices,
    // sizes or values a file could have made inconsistent.
    void PrepareDecision() {
        const cv::Mat svs = svm->getSupportVectors();
        cv::Mat a, idx;
        rho = static_cast<float>(svm->getDecisionFunction(0, a, idx));
        gamma = static_cast<float>(svm->getGamma());
        PERCEPT_ENSURE(svs.type() == CV_32F && svs.rows > 0, "the SVM has no support vectors");
        PERCEPT_ENSURE(idx.type() == CV_32S && (a.depth() == CV_64F || a.depth() == CV_32F),
                       "the SVM's decision function has the wrong types");
        const int n = idx.rows * idx.cols;
        PERCEPT_ENSURE(n > 0 && n == static_cast<int>(a.total()) && n <= svs.rows,
                       "the SVM's decision function has {} indices and {} weights for {} support vectors", n,
                       a.total(), svs.rows);
        PERCEPT_ENSURE(std::isfinite(rho) && std::isfinite(gamma) && gamma > 0, "the SVM's rho or gamma is not finite");
        sv.resize(n, svs.cols);
        alpha.resize(n);
        for (int i = 0; i < n; ++i) {
            const int k = idx.at<int>(i);
            PERCEPT_ENSURE(k >= 0 && k < svs.rows, "the SVM's support vector index {} is outside 0..{}", k, svs.rows - 1);
            for (int j = 0; j < svs.cols; ++j) sv(i, j) = svs.at<float>(k, j);
            alpha[i] = static_cast<float>(a.depth() == CV_64F ? a.at<double>(i) : a.at<float>(i));
        }
        PERCEPT_ENSURE(sv.allFinite() && alpha.allFinite(), "the SVM's support vectors or weights are not finite");
        sv_norm2 = sv.rowwise().squaredNorm();
    }
};

FallModel::FallModel(ModelKind kind, std::unique_ptr<Impl> impl) : kind_(kind), impl_(std::move(impl)) {}
FallModel::~FallModel() = default;
FallModel::FallModel(FallModel&&) noexcept = default;
FallModel& FallModel::operator=(FallModel&&) noexcept = default;

namespace {

void CheckSet(const TrainingSet& set, int features) {
    PERCEPT_ENSURE(set.features == features, "the training set has {} features, the model needs {}", set.features,
                   features);
    PERCEPT_ENSURE(set.size() > 0, "the training set is empty");
    const std::size_t pos = set.Positives();
    PERCEPT_ENSURE(pos > 0 && pos < set.size(), "the training set has {} positives of {}: both classes are needed",
                   pos, set.size());
}

// Standardizes the set into a CV_32F matrix; fills mean/scale.
cv::Mat Standardize(const TrainingSet& set, FallModel::Impl& m) {
    const int n = static_cast<int>(set.size()), d = set.features;
    m.mean.assign(d, 0.f);
    m.scale.assign(d, 1.f);
    std::vector<double> sum(d, 0), sq(d, 0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < d; ++j) {
            const double v = set.x[static_cast<std::size_t>(i) * d + j];
            sum[j] += v;
            sq[j] += v * v;
        }
    for (int j = 0; j < d; ++j) {
        const double mu = sum[j] / n;
        const double var = std::max(0.0, sq[j] / n - mu * mu);
        m.mean[j] = static_cast<float>(mu);
        m.scale[j] = var > 1e-12 ? static_cast<float>(1.0 / std::sqrt(var)) : 1.f;
    }
    cv::Mat x(n, d, CV_32F);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < d; ++j)
            x.at<float>(i, j) = (set.x[static_cast<std::size_t>(i) * d + j] - m.mean[j]) * m.scale[j];
    return x;
}

cv::Mat Labels(const TrainingSet& set) {
    cv::Mat y(static_cast<int>(set.size()), 1, CV_32S);
    for (int i = 0; i < y.rows; ++i) y.at<int>(i) = set.y[static_cast<std::size_t>(i)];
    return y;
}

}  // namespace

FallModel FallModel::TrainSvm(ModelKind kind, const TrainingSet& set, const SvmParams& p) {
    PERCEPT_ENSURE(kind != ModelKind::kBaseline, "the baseline is a random forest, not an SVM");
    CheckSet(set, FeatureCount(kind));
    PERCEPT_ENSURE(p.c > 0 && p.gamma > 0 && p.k_fold >= 2, "SVM parameters: C and gamma must be > 0, k-fold >= 2");
    auto impl = std::make_unique<Impl>();
    const cv::Mat x = Standardize(set, *impl);
    const cv::Mat y = Labels(set);
    impl->svm = cv::ml::SVM::create();
    impl->svm->setType(cv::ml::SVM::C_SVC);
    impl->svm->setKernel(cv::ml::SVM::RBF);
    impl->svm->setC(p.c);
    impl->svm->setGamma(p.gamma);
    impl->svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-4));
    if (p.positive_weight != 1.0) {
        cv::Mat w = (cv::Mat_<double>(2, 1) << 1.0, p.positive_weight);
        impl->svm->setClassWeights(w);
    }
    const cv::Ptr<cv::ml::TrainData> data = cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y);
    bool ok;
    if (p.grid_search) {
        const cv::ml::ParamGrid cg(p.c_min, p.c_max, p.c_step), gg(p.gamma_min, p.gamma_max, p.gamma_step);
        const auto none = cv::ml::ParamGrid(0, 0, 0);
        ok = impl->svm->trainAuto(data, p.k_fold, cg, gg, none, none, none, none, true);
    } else {
        ok = impl->svm->train(data);
    }
    PERCEPT_ENSURE(ok && impl->svm->isTrained(), "SVM training failed");
    // Which side of OpenCV's raw decision value is class 1: check on the training positives.
    cv::Mat raw;
    impl->svm->predict(x, raw, cv::ml::StatModel::RAW_OUTPUT);
    double pos_sum = 0;
    for (int i = 0; i < x.rows; ++i) pos_sum += (set.y[static_cast<std::size_t>(i)] ? 1 : -1) * raw.at<float>(i);
    impl->sign = pos_sum >= 0 ? 1.f : -1.f;
    impl->PrepareDecision();
    FallModel m(kind, std::move(impl));
    m.c_ = m.impl_->svm->getC();
    m.gamma_ = m.impl_->svm->getGamma();
    return m;
}

FallModel FallModel::TrainForest(const TrainingSet& set, const ForestParams& p) {
    CheckSet(set, FeatureCount(ModelKind::kBaseline));
    auto impl = std::make_unique<Impl>();
    const cv::Mat x = Standardize(set, *impl);
    cv::Mat y = Labels(set);
    impl->forest = cv::ml::RTrees::create();
    impl->forest->setMaxDepth(p.max_depth);
    impl->forest->setMinSampleCount(p.min_samples);
    impl->forest->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, p.trees, 0));
    impl->forest->setCalculateVarImportance(false);
    const bool ok = impl->forest->train(cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y));
    PERCEPT_ENSURE(ok && impl->forest->isTrained(), "random forest training failed");
    return FallModel(ModelKind::kBaseline, std::move(impl));
}

float FallModel::Score(std::span<const float> f) const {
    const int d = FeatureCount(kind_);
    PERCEPT_ENSURE(static_cast<int>(f.size()) == d, "{} model: {} features given, {} expected", ToString(kind_),
                   f.size(), d);
    impl_->row.resize(static_cast<std::size_t>(d));
    for (int j = 0; j < d; ++j) {
        if (!std::isfinite(f[j])) return -std::numeric_limits<float>::infinity();
        impl_->row[j] = (f[j] - impl_->mean[j]) * impl_->scale[j];
    }
    const cv::Mat x(1, d, CV_32F, impl_->row.data());
    if (impl_->svm) return impl_->sign * impl_->svm->predict(x, cv::noArray(), cv::ml::StatModel::RAW_OUTPUT);
    cv::Mat votes;
    impl_->forest->getVotes(x, votes, 0);
    // Row 0 holds the class labels, row 1 the votes per class.
    float pos = 0, total = 0;
    for (int k = 0; k < votes.cols; ++k) {
        const float v = static_cast<float>(votes.at<int>(1, k));
        total += v;
        if (votes.at<int>(0, k) == 1) pos = v;
    }
    return total > 0 ? (2 * pos - total) / total : -1.f;
}

void FallModel::ScoreBatch(std::span<const float> rows, std::span<float> scores) const {
    const int d = FeatureCount(kind_);
    const std::size_t n = scores.size();
    PERCEPT_ENSURE(rows.size() == n * static_cast<std::size_t>(d), "{} model: {} values for {} rows of {}",
                   ToString(kind_), rows.size(), n, d);
    if (n == 0) return;
    if (!impl_->svm) {
        for (std::size_t i = 0; i < n; ++i) scores[i] = Score(rows.subspan(i * d, static_cast<std::size_t>(d)));
        return;
    }
    const Impl& m = *impl_;
    Eigen::MatrixXf x(static_cast<Eigen::Index>(n), d);
    std::vector<bool> finite(n, true);
    for (std::size_t i = 0; i < n; ++i)
        for (int j = 0; j < d; ++j) {
            const float v = rows[i * d + j];
            if (!std::isfinite(v)) finite[i] = false;
            x(static_cast<Eigen::Index>(i), j) = finite[i] ? (v - m.mean[j]) * m.scale[j] : 0.f;
        }
    // |x - sv|^2 = |x|^2 + |sv|^2 - 2 x.sv for every pair at once.
    Eigen::MatrixXf k = (-2.f * x) * m.sv.transpose();
    k.colwise() += x.rowwise().squaredNorm();
    k.rowwise() += m.sv_norm2.transpose();
    k = (-m.gamma * k.array().max(0.f)).exp().matrix();
    const Eigen::VectorXf f = k * m.alpha;
    for (std::size_t i = 0; i < n; ++i)
        scores[i] = finite[i] ? m.sign * (f[static_cast<Eigen::Index>(i)] - m.rho) : -std::numeric_limits<float>::infinity();
}

void FallModel::Save(const std::filesystem::path& file) const {
    cv::FileStorage fs(file.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    PERCEPT_ENSURE(fs.isOpened(), "{}: cannot write the model", file.string());
    fs << "percept_fall_model" << 1;
    fs << "kind" << ToString(kind_);
    fs << "features" << FeatureCount(kind_);
    fs << "provenance" << provenance_;
    fs << "c" << c_ << "gamma" << gamma_;
    fs << "mean" << impl_->mean << "scale" << impl_->scale;
    fs << "sign" << impl_->sign;
    fs << "model" << "{";
    if (impl_->svm) impl_->svm->write(fs);
    else impl_->forest->write(fs);
    fs << "}";
    fs << "end" << "percept_fall_model";
    fs.release();
}

namespace {

// Text (YAML) models: a quarter of limits::kMaxModelFileBytes, as OpenCV's parser holds several
// times the text in memory. The shipped forest is ~2 MB.
constexpr std::uintmax_t kMaxModelBytes = limits::kMaxModelFileBytes / 4;
constexpr int kMaxNesting = 32;                            // the files nest 4-6 deep

// Rejects what OpenCV's YAML parser cannot take safely, before it sees it: an absurd size, or
// nesting deep enough to exhaust its recursion (a 100 KB file of '[' crashed it).
void CheckModelText(const std::filesystem::path& file) {
    const std::string name = file.string();
    const auto bytes = std::filesystem::file_size(file);
    PERCEPT_ENSURE(bytes <= kMaxModelBytes, "{}: {} bytes, more than a model file can be ({} MB)", name, bytes,
                   kMaxModelBytes >> 20);
    std::ifstream in(file, std::ios::binary);
    int depth = 0;
    bool quoted = false;
    char ch;
    while (in.get(ch)) {
        if (ch == '"') quoted = !quoted;
        if (quoted) continue;
        if (ch == '[' || ch == '{') {
            PERCEPT_ENSURE(++depth <= kMaxNesting, "{}: nested deeper than {} levels: not a model file", name,
                           kMaxNesting);
        } else if (ch == ']' || ch == '}') {
            depth = std::max(0, depth - 1);
        }
    }
}

}  // namespace

FallModel FallModel::ReadOpened(const cv::FileStorage& fs, const std::string& name, ModelKind expected) {
    if (fs["percept_fall_model"].empty())
        PERCEPT_THROW("{}: not a percept fall model (no 'percept_fall_model' key)", name);
    const std::string kind = static_cast<std::string>(fs["kind"]);
    if (kind != ToString(expected))
        PERCEPT_THROW("{}: a '{}' model, but a '{}' model is needed", name, kind, ToString(expected));
    if (static_cast<std::string>(fs["end"]) != "percept_fall_model")
        PERCEPT_THROW("{}: truncated model file (no end marker)", name);
    auto impl = std::make_unique<Impl>();
    fs["mean"] >> impl->mean;
    fs["scale"] >> impl->scale;
    impl->sign = static_cast<float>(fs["sign"]);
    const int d = FeatureCount(expected);
    if (static_cast<int>(impl->mean.size()) != d || static_cast<int>(impl->scale.size()) != d ||
        static_cast<int>(fs["features"]) != d)
        PERCEPT_THROW("{}: the model's scaling has {} features, a {} model needs {}", name, impl->mean.size(), kind, d);
    for (std::size_t j = 0; j < impl->mean.size(); ++j)
        if (!std::isfinite(impl->mean[j]) || !std::isfinite(impl->scale[j]))
            PERCEPT_THROW("{}: the model's scaling of feature {} is not finite", name, j);
    if (!std::isfinite(impl->sign) || (impl->sign != 1.f && impl->sign != -1.f))
        PERCEPT_THROW("{}: the model's sign must be 1 or -1", name);
    try {
        if (expected == ModelKind::kBaseline) {
            impl->forest = cv::ml::RTrees::create();
            impl->forest->read(fs["model"]);
            PERCEPT_ENSURE(impl->forest->isTrained(), "{}: the forest in the file is empty", name);
        } else {
            // OpenCV reads sv_count weights and indices and ignores the rest: a file whose
            // counts disagree is not the model it claims to be.
            const cv::FileNode df = fs["model"]["decision_functions"];
            PERCEPT_ENSURE(df.isSeq() && df.size() == 1, "{}: the SVM needs one decision function", name);
            const cv::FileNode f0 = df[0];
            const int count = static_cast<int>(f0["sv_count"]);
            const cv::FileNode svs = fs["model"]["support_vectors"];
            PERCEPT_ENSURE(count > 0 && f0["alpha"].isSeq() && static_cast<int>(f0["alpha"].size()) == count &&
                               (f0["index"].empty() || static_cast<int>(f0["index"].size()) == count) &&
                               svs.isSeq() && static_cast<int>(svs.size()) >= count,
                           "{}: malformed model: sv_count {} disagrees with its weights, indices or support vectors", name,
                           count);
            impl->svm = cv::ml::SVM::create();
            impl->svm->read(fs["model"]);
            PERCEPT_ENSURE(impl->svm->isTrained() && impl->svm->getVarCount() == d &&
                               impl->svm->getKernelType() == cv::ml::SVM::RBF,
                           "{}: the SVM in the file is empty, not RBF or has the wrong size", name);
            impl->PrepareDecision();
        }
    } catch (const cv::Exception& e) {
        PERCEPT_THROW("{}: malformed model ({})", name, e.what());
    } catch (const Error& e) {
        PERCEPT_THROW("{}: malformed model: {}", name, e.what());
    } catch (const std::exception& e) {  // e.g. bad_alloc from a huge sv_count
        PERCEPT_THROW("{}: malformed model ({})", name, e.what());
    }
    FallModel m(expected, std::move(impl));
    m.c_ = static_cast<double>(fs["c"]);
    m.gamma_ = static_cast<double>(fs["gamma"]);
    m.provenance_ = static_cast<std::string>(fs["provenance"]);
    return m;
}

FallModel FallModel::Load(const std::filesystem::path& file, ModelKind expected) {
    const std::string name = file.string();
    PERCEPT_ENSURE(std::filesystem::is_regular_file(file), "{}: no such model file", name);
    CheckModelText(file);
    cv::FileStorage fs;
    try {
        fs.open(name, cv::FileStorage::READ);
    } catch (const std::exception& e) {  // cv::Exception, and std::length_error from its parser
        PERCEPT_THROW("{}: not a readable model file ({})", name, e.what());
    }
    PERCEPT_ENSURE(fs.isOpened(), "{}: not a readable model file", name);
    // OpenCV asserts (throws cv::Exception) on nodes of the wrong kind, e.g. a top level that is
    // a list: every such case is this file's error.
    try {
        return ReadOpened(fs, name, expected);
    } catch (const Error&) {
        throw;
    } catch (const cv::Exception& e) {
        PERCEPT_THROW("{}: malformed model ({})", name, e.what());
    } catch (const std::exception& e) {
        PERCEPT_THROW("{}: malformed model ({})", name, e.what());
    }
}

}  // namespace percept::fall
