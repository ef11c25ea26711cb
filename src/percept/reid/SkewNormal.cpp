#include "percept/reid/SkewNormal.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace percept::reid {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxShape = 30.0;

// log Phi(t), also far in the lower tail where Phi underflows (Mills' ratio expansion).
double LogNormalCdf(double t) {
    if (t > -30.0) return std::log(0.5 * std::erfc(-t / std::sqrt(2.0)));
    const double t2 = t * t;
    return -0.5 * t2 - std::log(-t) - 0.5 * std::log(2 * kPi) + std::log1p(-1.0 / t2 + 3.0 / (t2 * t2));
}

// Nelder-Mead minimisation in 3 dimensions (standard coefficients 1, 2, 0.5, 0.5).
template <typename F>
std::array<double, 3> Minimise(F f, std::array<double, 3> x0, const std::array<double, 3>& step) {
    using P = std::array<double, 3>;
    std::array<P, 4> s;
    std::array<double, 4> v;
    s[0] = x0;
    for (int i = 0; i < 3; ++i) {
        s[i + 1] = x0;
        s[i + 1][i] += step[i];
    }
    for (int i = 0; i < 4; ++i) v[i] = f(s[i]);
    auto lerp = [](const P& a, const P& b, double t) {
        P r;
        for (int k = 0; k < 3; ++k) r[k] = a[k] + t * (b[k] - a[k]);
        return r;
    };
    for (int it = 0; it < 4000; ++it) {
        std::array<int, 4> o{0, 1, 2, 3};
        std::sort(o.begin(), o.end(), [&](int a, int b) { return v[a] < v[b]; });
        std::array<P, 4> ss;
        std::array<double, 4> vv;
        for (int i = 0; i < 4; ++i) ss[i] = s[o[i]], vv[i] = v[o[i]];
        s = ss, v = vv;
        if (std::abs(v[3] - v[0]) <= 1e-12 * (1.0 + std::abs(v[0]))) break;
        P c{0, 0, 0};
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) c[k] += s[i][k] / 3.0;
        const P r = lerp(c, s[3], -1.0);
        const double fr = f(r);
        if (fr < v[0]) {
            const P e = lerp(c, s[3], -2.0);
            const double fe = f(e);
            if (fe < fr) s[3] = e, v[3] = fe;
            else s[3] = r, v[3] = fr;
        } else if (fr < v[2]) {
            s[3] = r, v[3] = fr;
        } else {
            const P k = fr < v[3] ? lerp(c, r, 0.5) : lerp(c, s[3], 0.5);
            const double fk = f(k);
            if (fk < std::min(fr, v[3])) {
                s[3] = k, v[3] = fk;
            } else {  // shrink towards the best
                for (int i = 1; i < 4; ++i) s[i] = lerp(s[0], s[i], 0.5), v[i] = f(s[i]);
            }
        }
    }
    return s[static_cast<std::size_t>(std::min_element(v.begin(), v.end()) - v.begin())];
}

}  // namespace

double SkewNormal::LogPdf(double x) const {
    const double z = (x - location) / scale;
    return std::log(2.0) - std::log(scale) - 0.5 * std::log(2 * kPi) - 0.5 * z * z + LogNormalCdf(shape * z);
}

double SkewNormal::Pdf(double x) const { return std::exp(LogPdf(x)); }

double SkewNormal::Mean() const {
    const double delta = shape / std::sqrt(1 + shape * shape);
    return location + scale * delta * std::sqrt(2 / kPi);
}

double SkewNormal::StdDev() const {
    const double delta = shape / std::sqrt(1 + shape * shape);
    return scale * std::sqrt(1 - 2 * delta * delta / kPi);
}

double MeanLogLikelihood(const SkewNormal& d, const std::vector<double>& samples) {
    double sum = 0;
    for (double x : samples) sum += d.LogPdf(x);
    return samples.empty() ? 0.0 : sum / double(samples.size());
}

SkewNormal FitSkewNormal(const std::vector<double>& samples) {
    if (samples.size() < 3) PERCEPT_THROW("a skew-normal fit needs at least 3 samples, got {}", samples.size());
    for (double x : samples)
        if (!std::isfinite(x)) PERCEPT_THROW("a skew-normal fit got a non-finite sample");
    const double n = double(samples.size());
    const double mean = std::accumulate(samples.begin(), samples.end(), 0.0) / n;
    double m2 = 0, m3 = 0;
    for (double x : samples) m2 += (x - mean) * (x - mean), m3 += (x - mean) * (x - mean) * (x - mean);
    m2 /= n, m3 /= n;
    if (m2 <= 1e-300) PERCEPT_THROW("a skew-normal fit got {} equal samples", samples.size());
    // Method of moments (Azzalini): the skewness gives |delta|, then omega and xi.
    const double skew = std::clamp(m3 / std::pow(m2, 1.5), -0.99, 0.99);
    const double g = std::pow(std::abs(skew), 2.0 / 3.0);
    const double delta = std::copysign(std::sqrt(kPi / 2 * g / (g + std::pow((4 - kPi) / 2, 2.0 / 3.0))), skew);
    const double alpha0 = std::clamp(delta / std::sqrt(1 - delta * delta), -kMaxShape, kMaxShape);
    const double omega0 = std::sqrt(m2 / (1 - 2 * delta * delta / kPi));
    const double xi0 = mean - omega0 * delta * std::sqrt(2 / kPi);
    auto nll = [&](const std::array<double, 3>& p) {
        if (std::abs(p[2]) > kMaxShape || std::abs(p[1]) > 50) return 1e300;
        const SkewNormal d{p[0], std::exp(p[1]), p[2]};
        double s = 0;
        for (double x : samples) s -= d.LogPdf(x);
        return std::isfinite(s) ? s : 1e300;
    };
    const double sd = std::sqrt(m2);
    auto best = Minimise(nll, {xi0, std::log(omega0), alpha0}, {0.5 * sd, 0.3, 1.0});
    best = Minimise(nll, best, {0.1 * sd, 0.1, 0.3});  // a restart refines a collapsed simplex
    return {best[0], std::exp(best[1]), best[2]};
}

}  // namespace percept::reid
