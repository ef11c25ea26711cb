// Linear SVM training with dlib (kept in its own file: dlib's headers are heavy).
#include "percept/core/Error.hpp"
#include "percept/detect/PersonClassifier.hpp"

#include <dlib/svm.h>

namespace percept::detect {

LinearSvm TrainLinearSvm(const std::vector<std::vector<float>>& positives,
                         const std::vector<std::vector<float>>& negatives, double c) {
    if (positives.empty() || negatives.empty())
        PERCEPT_THROW("training a person classifier needs positives and negatives ({} and {} given)", positives.size(),
                      negatives.size());
    const std::size_t dim = positives.front().size();
    using Sample = dlib::matrix<double, 0, 1>;
    std::vector<Sample> samples;
    std::vector<double> labels;
    samples.reserve(positives.size() + negatives.size());
    const auto add = [&](const std::vector<std::vector<float>>& set, double label) {
        for (const auto& v : set) {
            if (v.size() != dim) PERCEPT_THROW("training vectors differ in size ({} and {})", v.size(), dim);
            Sample s(static_cast<long>(dim));
            for (std::size_t i = 0; i < dim; ++i) s(static_cast<long>(i)) = v[i];
            samples.push_back(std::move(s));
            labels.push_back(label);
        }
    };
    add(positives, +1);
    add(negatives, -1);
    dlib::svm_c_linear_dcd_trainer<dlib::linear_kernel<Sample>> trainer;
    trainer.set_c(c);
    trainer.include_bias(true);
    trainer.set_epsilon(1e-3);
    trainer.set_max_iterations(2000);
    const auto df = trainer.train(samples, labels);
    // dlib: f(x) = w . x - b, positive for label +1.
    LinearSvm out;
    const Sample& w = df.basis_vectors(0);
    out.weights.resize(dim);
    for (std::size_t i = 0; i < dim; ++i) out.weights[i] = static_cast<float>(w(static_cast<long>(i)) * df.alpha(0));
    out.bias = static_cast<float>(df.b);
    return out;
}

}  // namespace percept::detect
