#pragma once
/// The RANSAC loop percept's plane fits share (the people detector's floor, the fall detector's
/// two floor planes): hypotheses through three samples, scored by their inliers.

#include <cstddef>
#include <optional>

namespace percept {

/// The best of `iterations` hypotheses over `n` candidates. Each iteration draws three
/// candidates with `rng.Next() % n` (in that order, also when the hypothesis is then refused, so
/// that a seed gives the same draws), makes a model with `make(i0, i1, i2)` (nullopt: refused:
/// degenerate or implausible), and counts the inliers among every `step`-th candidate with
/// `inlier(model, k)`. The model with the most inliers wins; a tie keeps the earlier. nullopt
/// when n < 3 or no hypothesis was made. Refinement (least squares on the inliers) is the
/// caller's: the models differ (a plane n.x + d = 0, a height field z = ax + by + c).
template <class Model, class Rng, class Make, class IsInlier>
std::optional<Model> RansacThreePoint(std::size_t n, int iterations, std::size_t step, Rng& rng,
                                      Make&& make, IsInlier&& inlier) {
    if (n < 3 || step == 0) return std::nullopt;
    std::optional<Model> best;
    std::size_t best_count = 0;
    for (int it = 0; it < iterations; ++it) {
        const std::size_t i0 = rng.Next() % n;
        const std::size_t i1 = rng.Next() % n;
        const std::size_t i2 = rng.Next() % n;
        const std::optional<Model> h = make(i0, i1, i2);
        if (!h) continue;
        std::size_t count = 0;
        for (std::size_t k = 0; k < n; k += step) count += inlier(*h, k) ? 1 : 0;
        if (count > best_count) {
            best_count = count;
            best = h;
        }
    }
    return best;
}

}  // namespace percept
