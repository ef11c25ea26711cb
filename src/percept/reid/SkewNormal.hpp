#pragma once
/// The skew-normal distribution (Azzalini): the model of the same-person and different-person
/// descriptor distances of the face identifier (seed Sec. 5.2.5, Fig. 5.6), fitted by maximum
/// likelihood.
///
///   f(x) = 2 / omega * phi(z) * Phi(alpha * z),  z = (x - location) / omega

#include <vector>

namespace percept::reid {

struct SkewNormal {
    double location = 0;  ///< xi
    double scale = 1;     ///< omega > 0
    double shape = 0;     ///< alpha; 0 is the normal distribution

    double LogPdf(double x) const;
    double Pdf(double x) const;
    double Mean() const;
    double StdDev() const;
};

/// The maximum-likelihood skew-normal of `samples` (Nelder-Mead on location, log scale and
/// shape, started from the method of moments; |shape| is kept <= 30, where the density is
/// already a half-normal). Throws percept::Error with fewer than 3 samples, a non-finite
/// sample, or samples that are all equal.
SkewNormal FitSkewNormal(const std::vector<double>& samples);

/// The mean log-likelihood of `samples` under `d` (for reports and tests).
double MeanLogLikelihood(const SkewNormal& d, const std::vector<double>& samples);

}  // namespace percept::reid
