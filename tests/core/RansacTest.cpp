// The shared three-point RANSAC loop (core/Ransac.hpp): it finds a plane among outliers, keeps
// the earlier of two equal hypotheses, and draws the same candidates for the same seed whether
// hypotheses are refused or not (the fall models depend on those draws).
#include "percept/core/Random.hpp"
#include "percept/core/Ransac.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <vector>

namespace percept {
namespace {

struct HeightField {
    double a, b, c;  // z = ax + by + c
    double Height(const Eigen::Vector3d& p) const { return p.z() - (a * p.x() + b * p.y() + c); }
};

std::optional<HeightField> Through(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                   const Eigen::Vector3d& p2) {
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    if (std::abs(n.z()) < 1e-9) return std::nullopt;
    const double a = -n.x() / n.z(), b = -n.y() / n.z();
    return HeightField{a, b, p0.z() - a * p0.x() - b * p0.y()};
}

TEST(Ransac, FindsThePlaneAmongOutliers) {
    Rng noise(3);
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 600; ++i) {  // 60 % on z = 0.1 x - 0.2 y + 0.5, the rest anywhere
        const double x = noise.Uniform(-2, 2), y = noise.Uniform(-2, 2);
        pts.emplace_back(
            x, y,
            i % 5 < 3 ? 0.1 * x - 0.2 * y + 0.5 + noise.Gaussian(0, 0.005) : noise.Uniform(-1, 3));
    }
    XorShift64 rng(7);
    const auto best = RansacThreePoint<HeightField>(
        pts.size(), 200, 1, rng,
        [&](std::size_t i, std::size_t j, std::size_t k) {
            return Through(pts[i], pts[j], pts[k]);
        },
        [&](const HeightField& f, std::size_t k) { return std::abs(f.Height(pts[k])) < 0.02; });
    ASSERT_TRUE(best.has_value());
    EXPECT_NEAR(best->a, 0.1, 0.03);
    EXPECT_NEAR(best->b, -0.2, 0.03);
    EXPECT_NEAR(best->c, 0.5, 0.03);
}

TEST(Ransac, DrawsTheSameCandidatesWhateverIsRefusedAndTiesKeepTheEarlier) {
    std::vector<std::size_t> all, some;
    XorShift64 a(11), b(11);
    auto count_all = [](const int&, std::size_t) { return true; };  // every hypothesis ties
    const auto first = RansacThreePoint<int>(
        50, 20, 1, a,
        [&](std::size_t i, std::size_t j, std::size_t k) -> std::optional<int> {
            all.insert(all.end(), {i, j, k});
            return static_cast<int>(all.size());
        },
        count_all);
    int made = 0;
    RansacThreePoint<int>(
        50, 20, 1, b,
        [&](std::size_t i, std::size_t j, std::size_t k) -> std::optional<int> {
            some.insert(some.end(), {i, j, k});
            if (++made % 2) return std::nullopt;  // every other hypothesis refused
            return 0;
        },
        count_all);
    EXPECT_EQ(all, some);
    ASSERT_TRUE(first.has_value());
    EXPECT_EQ(*first, 3);  // the first hypothesis; the 19 that tie with it do not replace it
    XorShift64 c(1);
    EXPECT_FALSE(RansacThreePoint<int>(
        2, 10, 1, c, [](auto, auto, auto) { return std::optional<int>(1); }, count_all));
}

}  // namespace
}  // namespace percept
