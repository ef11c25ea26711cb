// Lifting 2D joints with the median depth of a disc (thesis Eqs. 4.2-4.4) on synthetic depth
// with noise, holes and a depth edge.
#include "TestSupport.hpp"

#include "percept/pose/Lifting.hpp"

#include <Eigen/Eigenvalues>

#include <random>

namespace percept::test {
namespace {

constexpr int kW = 512, kH = 424;
const Intrinsics kK(kW, kH, 365.0, 365.0, 256.0, 212.0);

// A wall at 4 m and a person-sized box at 2 m (columns 200..299, rows 80..399), noise sigma
// 10 mm, 15 % of the pixels missing, and a 24x24 hole on the person.
DepthImage Scene(std::mt19937& rng) {
    std::normal_distribution<double> noise(0.0, 10.0);
    std::uniform_real_distribution<double> u(0, 1);
    DepthImage d(kW, kH);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const bool person = x >= 200 && x < 300 && y >= 80 && y < 400;
            const double mm = (person ? 2000.0 : 4000.0) + noise(rng);
            const bool hole = (x >= 240 && x < 264 && y >= 200 && y < 224) || u(rng) < 0.15;
            d(x, y) = hole ? 0 : static_cast<std::uint16_t>(std::lround(mm));
        }
    return d;
}

Skeleton2D OneJoint(const Eigen::Vector2d& pixel) {
    Skeleton2D s;
    s[Joint::kNose] = {pixel, 0.9f, true};
    return s;
}

struct ErrorStats {
    double mean_mm = 0;
    int lifted = 0, gross = 0;  // gross: more than 0.5 m off (on the wall)
};

template <typename Sampler>
ErrorStats Measure(const DepthImage& depth, const pose::LiftConfig& cfg, Sampler&& sample, int n) {
    ErrorStats s;
    for (int i = 0; i < n; ++i) {
        const auto l = pose::LiftSkeleton(OneJoint(sample(i)), depth.View(), kK, cfg);
        if (!l[Joint::kNose].valid) continue;
        const double e = std::abs(l[Joint::kNose].position.z() - 2.0);
        s.mean_mm += 1000 * e, ++s.lifted, s.gross += e > 0.5;
    }
    if (s.lifted) s.mean_mm /= s.lifted;
    return s;
}

void Print(const char* what, const ErrorStats& m, const ErrorStats& s) {
    std::cout << what << ": median " << m.mean_mm << " mm (" << m.lifted << " lifted, " << m.gross
              << " on the wall), single pixel " << s.mean_mm << " mm (" << s.lifted << " lifted, "
              << s.gross << " on the wall)\n";
}

pose::LiftConfig SinglePixel() {
    pose::LiftConfig c;
    c.radius_px = 0.0;  // the depth under the joint pixel only
    c.min_valid = 1;
    return c;
}

TEST(Lifting, MedianBeatsSinglePixelInNoiseAndHoles) {
    std::mt19937 rng(3);
    const DepthImage depth = Scene(rng);
    std::uniform_real_distribution<double> ux(206, 294), uy(86, 394);
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 400; ++i) {
        Eigen::Vector2d p(ux(rng), uy(rng));
        if (p.x() >= 236 && p.x() < 268 && p.y() >= 196 && p.y() < 228) continue;  // the big hole
        pts.push_back(p);
    }
    auto at = [&](int i) { return pts[i]; };
    const auto m = Measure(depth, {}, at, static_cast<int>(pts.size()));
    const auto s = Measure(depth, SinglePixel(), at, static_cast<int>(pts.size()));
    Print("inside the person", m, s);
    EXPECT_LT(m.mean_mm, 0.4 * s.mean_mm);      // ~40 samples: the noise averages out
    EXPECT_EQ(m.lifted, static_cast<int>(pts.size()));  // a hole under the pixel loses nothing
    EXPECT_LT(s.lifted, static_cast<int>(0.9 * pts.size()));
}

TEST(Lifting, NearSurfaceMedianBeatsSinglePixelOnEdges) {
    std::mt19937 rng(4);
    const DepthImage depth = Scene(rng);
    std::uniform_real_distribution<double> along(90, 390), inset(0.0, 3.0), jitter(-1.5, 1.5);
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 400; ++i)  // within 3 px of the silhouette, with 2D noise
        pts.emplace_back(i % 2 ? 200 + inset(rng) + jitter(rng) : 299 - inset(rng) + jitter(rng), along(rng));
    auto at = [&](int i) { return pts[i]; };
    const auto m = Measure(depth, {}, at, 400);
    const auto s = Measure(depth, SinglePixel(), at, 400);
    pose::LiftConfig plain;
    plain.prefer_near = false;
    const auto p = Measure(depth, plain, at, 400);
    Print("on the silhouette edge", m, s);
    std::cout << "  plain median of the disc (Eq. 4.3): " << p.mean_mm << " mm, " << p.gross << " on the wall\n";
    EXPECT_LT(m.gross, s.gross / 4 + 1);
    EXPECT_LT(m.mean_mm, 0.3 * s.mean_mm);
    EXPECT_GT(m.lifted, s.lifted);
}

TEST(Lifting, MissingDepthStaysMissing) {
    std::mt19937 rng(4);
    const DepthImage depth = Scene(rng);
    const auto s = pose::LiftSkeleton(OneJoint({252, 212}), depth.View(), kK);  // centre of the hole
    EXPECT_FALSE(s[Joint::kNose].valid);
    Skeleton2D invalid;
    invalid[Joint::kNose] = {Eigen::Vector2d(250, 150), 0.9f, false};
    EXPECT_FALSE(pose::LiftSkeleton(invalid, depth.View(), kK)[Joint::kNose].valid);
    // Off the image, or NaN pixels: missing, no read out of bounds.
    EXPECT_FALSE(pose::LiftSkeleton(OneJoint({-50, 10}), depth.View(), kK)[Joint::kNose].valid);
    EXPECT_FALSE(pose::LiftSkeleton(OneJoint({std::nan(""), 10}), depth.View(), kK)[Joint::kNose].valid);
    const DepthImage none(kW, kH, 1, 0);
    EXPECT_EQ(pose::LiftSkeleton(OneJoint({250, 150}), none.View(), kK).CountValid(), 0);
}

TEST(Lifting, UnprojectsThroughTheIntrinsicsAndGivesACovariance) {
    DepthImageF d(kW, kH, 1, 2.5f);
    d(100, 100) = std::nanf("");
    const Eigen::Vector2d px(100.0, 100.0);
    pose::LiftConfig sensor_only;  // the sensor's noise model alone
    sensor_only.axial_model_sigma_m = 0;
    const auto s = pose::LiftSkeleton(OneJoint(px), d.View(), kK, sensor_only);
    ASSERT_TRUE(s[Joint::kNose].valid);
    const Eigen::Vector3d expect = kK.Unproject(px, 2.5);
    EXPECT_LT((s[Joint::kNose].position - expect).norm(), 1e-9);
    const Eigen::Matrix3d C = s[Joint::kNose].covariance;
    EXPECT_LT((C - C.transpose()).norm(), 1e-15);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    // Axial sigma from the Kinect v2 model at 2.5 m: 1.5 - 1.25 + 1.875 = 2.125 mm.
    EXPECT_NEAR(std::sqrt(C(2, 2)), 2.125e-3, 1e-6);
    // By default the joint-centre model error is added along the ray (6 cm).
    const auto with_model = pose::LiftSkeleton(OneJoint(px), d.View(), kK);
    EXPECT_NEAR(std::sqrt(with_model[Joint::kNose].covariance(2, 2)), std::hypot(2.125e-3, 0.06), 1e-3);
    EXPECT_ERROR_CONTAINS(pose::LiftSkeleton(OneJoint(px), d.View(), kK.Resized(256, 212)), "intrinsics are for");
}

TEST(Lifting, EdgeJointsAreTrustedLess) {
    std::mt19937 rng(5);
    const DepthImage depth = Scene(rng);
    // With the plain median of the disc, the spread of a disc that mixes two surfaces widens
    // the axial variance.
    pose::LiftConfig plain;
    plain.prefer_near = false;
    plain.axial_model_sigma_m = 0;
    const auto inside = pose::LiftSkeleton(OneJoint({230, 120}), depth.View(), kK, plain);
    const auto edge = pose::LiftSkeleton(OneJoint({200.5, 120}), depth.View(), kK, plain);
    ASSERT_TRUE(inside[Joint::kNose].valid && edge[Joint::kNose].valid);
    EXPECT_GT(edge[Joint::kNose].covariance(2, 2), 10 * inside[Joint::kNose].covariance(2, 2));
}

TEST(Lifting, JointCentresLieBehindTheSkinAlongTheRay) {
    DepthImageF d(kW, kH, 1, 2.5f);
    Skeleton2D s;
    const Eigen::Vector2d px(300.0, 150.0);
    s[Joint::kLeftShoulder] = {px, 0.9f, true};
    s[Joint::kNose] = {px, 0.9f, true};
    const auto lifted = pose::LiftSkeleton(s, d.View(), kK);
    const Eigen::Vector3d skin = kK.Unproject(px, 2.5);
    // The shoulder centre is 5 cm behind the surface, on the viewing ray; the nose is on it.
    const Eigen::Vector3d shoulder = lifted[Joint::kLeftShoulder].position;
    EXPECT_NEAR((shoulder - skin).norm(), 0.05, 1e-9);
    EXPECT_LT(shoulder.normalized().cross(skin.normalized()).norm(), 1e-12);
    EXPECT_GT(shoulder.norm(), skin.norm());
    EXPECT_LT((lifted[Joint::kNose].position - skin).norm(), 1e-9);
    pose::LiftConfig plain;  // zero offsets: Eq. 4.4 as the thesis writes it
    plain.surface_offset_m.fill(0.0);
    EXPECT_LT((pose::LiftSkeleton(s, d.View(), kK, plain)[Joint::kLeftShoulder].position - skin).norm(), 1e-9);
}

TEST(Lifting, AJointFarInDepthFromTheRestOfTheBodyIsDropped) {
    // The person at 2.5 m; a wrist whose 2D position fell on the wall 4 m away.
    DepthImageF d(kW, kH, 1, 2.5f);
    for (int y = 0; y < kH; ++y)
        for (int x = 400; x < kW; ++x) d(x, y) = 4.0f;
    Skeleton2D s;
    const Joint body[] = {Joint::kNose, Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftHip, Joint::kRightHip};
    for (int i = 0; i < 5; ++i) s[body[i]] = {Eigen::Vector2d(200.0 + 10 * i, 150.0 + 20 * i), 0.9f, true};
    s[Joint::kLeftWrist] = {Eigen::Vector2d(450.0, 200.0), 0.9f, true};
    const auto lifted = pose::LiftSkeleton(s, d.View(), kK);
    EXPECT_FALSE(lifted[Joint::kLeftWrist].valid);
    for (Joint j : body) EXPECT_TRUE(lifted[j].valid);
    pose::LiftConfig off;
    off.max_depth_from_median_m = 0;  // the check disabled: the wrist is kept on the wall
    EXPECT_TRUE(pose::LiftSkeleton(s, d.View(), kK, off)[Joint::kLeftWrist].valid);
}

}  // namespace
}  // namespace percept::test
