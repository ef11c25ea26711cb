// The skew-normal likelihood and the Bayesian face identifier with Sinkhorn normalisation,
// on synthetic descriptors whose same/different distances match the real crops'.
#include "percept/core/Error.hpp"
#include "percept/eval/Reid.hpp"
#include "percept/core/Random.hpp"
#include "percept/reid/FaceIdentifier.hpp"
#include "percept/reid/SkewNormal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace percept::test {
namespace {

using reid::FaceEmbedding;
using reid::IdentifyMethod;
using State = reid::TrackIdentity::State;

TEST(SkewNormal, DensityMatchesLiteralValues) {
    // 2 phi(z) Phi(alpha z): phi(0) = 0.398942, 2 phi(1) Phi(2) = 2 * 0.241971 * 0.977250.
    EXPECT_NEAR((reid::SkewNormal{0, 1, 0}).Pdf(0), 0.398942, 1e-6);
    EXPECT_NEAR((reid::SkewNormal{0, 1, 5}).Pdf(0), 0.398942, 1e-6);
    EXPECT_NEAR((reid::SkewNormal{0, 1, 2}).Pdf(1), 2 * 0.241971 * 0.977250, 1e-5);
    EXPECT_NEAR((reid::SkewNormal{1, 2, 0}).Pdf(3), 0.241971 / 2, 1e-6);
    // Far in the lower tail the log density stays finite.
    EXPECT_TRUE(std::isfinite((reid::SkewNormal{0, 1, 20}).LogPdf(-10)));
}

TEST(SkewNormal, IntegratesToOneWithItsMeanAndSpread) {
    const reid::SkewNormal d{0.3, 0.15, 3.0};
    double mass = 0, m1 = 0, m2 = 0;
    const double h = 1e-4;
    for (double x = -1; x < 2; x += h) {
        const double p = d.Pdf(x) * h;
        mass += p, m1 += p * x, m2 += p * x * x;
    }
    EXPECT_NEAR(mass, 1.0, 1e-6);
    EXPECT_NEAR(m1, d.Mean(), 1e-6);
    EXPECT_NEAR(std::sqrt(m2 - m1 * m1), d.StdDev(), 1e-6);
}

TEST(SkewNormal, MaximumLikelihoodRecoversTheParameters) {
    // Samples by the stochastic representation xi + omega (delta |U0| + sqrt(1 - delta^2) U1).
    for (const double alpha : {-4.0, 0.0, 2.0, 6.0}) {
        Rng rng(7);
        const double xi = 0.4, omega = 0.12, delta = alpha / std::sqrt(1 + alpha * alpha);
        std::vector<double> x(20000);
        for (auto& v : x) v = xi + omega * (delta * std::abs(rng.Gaussian()) + std::sqrt(1 - delta * delta) * rng.Gaussian());
        const auto fit = reid::FitSkewNormal(x);
        const reid::SkewNormal truth{xi, omega, alpha};
        EXPECT_NEAR(fit.Mean(), truth.Mean(), 0.003) << alpha;
        EXPECT_NEAR(fit.StdDev(), truth.StdDev(), 0.003) << alpha;
        if (alpha != 0) {  // at alpha = 0 the shape is poorly identified (singular information)
            EXPECT_NEAR(fit.location, xi, 0.01) << alpha;
            EXPECT_NEAR(fit.scale, omega, 0.01) << alpha;
            EXPECT_NEAR(fit.shape, alpha, 0.25 * std::abs(alpha)) << alpha;
        }
        EXPECT_GE(reid::MeanLogLikelihood(fit, x), reid::MeanLogLikelihood({xi, omega, alpha}, x) - 1e-9);
    }
}

TEST(SkewNormal, FitRefusesTooFewEqualOrNonFiniteSamples) {
    EXPECT_THROW(reid::FitSkewNormal({1, 2}), Error);
    EXPECT_THROW(reid::FitSkewNormal({1, 1, 1, 1}), Error);
    EXPECT_THROW(reid::FitSkewNormal({1, 2, std::numeric_limits<double>::quiet_NaN()}), Error);
}

// Identities as centres with per-face noise: same-person pairs ~0.40 apart, different ~0.85,
// as the real crops measure (docs/results-faces.md).
struct Faces {
    Rng rng{11};
    std::vector<FaceEmbedding> centres;
    explicit Faces(int people) {
        for (int p = 0; p < people; ++p) {
            FaceEmbedding c;
            for (auto& v : c) v = static_cast<float>(rng.Gaussian(0, 0.047));
            centres.push_back(c);
        }
    }
    FaceEmbedding Of(int p) {
        FaceEmbedding f = centres[static_cast<std::size_t>(p)];
        for (auto& v : f) v += static_cast<float>(rng.Gaussian(0, 0.025));
        return f;
    }
    std::vector<FaceEmbedding> Several(int p, int n) {
        std::vector<FaceEmbedding> out;
        for (int i = 0; i < n; ++i) out.push_back(Of(p));
        return out;
    }
};

// Faces of `person` observed by `track` until it is decided (at most 10).
reid::TrackIdentity ObserveUntilDecided(reid::FaceIdentifier& id, reid::TrackKey track, Faces& f, int person) {
    reid::TrackIdentity r;
    for (int k = 0; k < 10 && r.state == State::kUndecided; ++k) r = id.Observe(track, f.Of(person));
    return r;
}

TEST(FaceIdentifier, SyntheticDistancesAreThoseOfTheRealCrops) {
    Faces f(20);
    double same = 0, diff = 0;
    for (int p = 0; p < 20; ++p) {
        same += reid::EmbeddingDistance(f.Of(p), f.Of(p)) / 20;
        diff += reid::EmbeddingDistance(f.Of(p), f.Of((p + 1) % 20)) / 20;
    }
    EXPECT_NEAR(same, 0.40, 0.03);
    EXPECT_NEAR(diff, 0.85, 0.05);
}

TEST(FaceIdentifier, AFirstFaceWithNoOneKnownIsANewPerson) {
    Faces f(1);
    reid::FaceIdentifier id;
    const auto r = id.Observe(1, f.Of(0));
    EXPECT_EQ(r.state, State::kNew);
    EXPECT_EQ(r.faces_at_decision, 1u);
    EXPECT_EQ(id.known().size(), 1u);
}

TEST(FaceIdentifier, RecognisesAKnownPersonAndHoldsTheIdentityWhileTheTrackLives) {
    Faces f(3);
    reid::FaceIdentifier id;
    for (int p = 0; p < 3; ++p) id.AddKnown({p + 1, "p" + std::to_string(p), f.Several(p, 3)});
    const auto r = ObserveUntilDecided(id, 100, f, 1);
    id.Observe(100, f.Of(1));  // faces after the decision are kept too
    ASSERT_EQ(r.state, State::kKnown);
    EXPECT_EQ(r.identity, 2);
    EXPECT_GT(r.probability, 0.95);
    EXPECT_LE(r.faces_at_decision, 3u);
    // A second live track with the same face cannot take identity 2.
    reid::TrackIdentity second;
    for (int k = 0; k < 10; ++k) second = id.Observe(101, f.Of(1));
    EXPECT_NE(second.identity, 2);
    // A snapshot has identity 2 with the live track's faces, and ends nothing.
    const auto snap = id.Snapshot();
    ASSERT_EQ(snap.size(), id.known().size());
    EXPECT_EQ(snap[1].id, 2);
    EXPECT_EQ(snap[1].faces.size(), 3u + r.faces_at_decision + 1);
    EXPECT_EQ(id.known().at(2).faces.size(), 3u);
    EXPECT_EQ(id.Identity(100)->identity, 2);
    // When the first track ends, identity 2 keeps its faces, the track's included.
    id.EndTrack(100);
    EXPECT_EQ(id.known().at(2).faces.size(), 3u + r.faces_at_decision + 1);
    // A new track can now take it again.
    const auto again = ObserveUntilDecided(id, 102, f, 1);
    EXPECT_EQ(again.state, State::kKnown);
    EXPECT_EQ(again.identity, 2);
}

TEST(FaceIdentifier, AStrangerBecomesANewPersonNotAKnownOne) {
    Faces f(4);
    reid::FaceIdentifier id;
    for (int p = 0; p < 3; ++p) id.AddKnown({p + 1, "", f.Several(p, 3)});
    const auto r = ObserveUntilDecided(id, 7, f, 3);
    EXPECT_EQ(r.state, State::kNew);
    EXPECT_EQ(r.identity, 4);
}

TEST(FaceIdentifier, PosteriorRowsSumToOneAndColumnsAtMostOne) {
    Faces f(4);
    reid::FaceIdentifierConfig cfg;
    cfg.accept_probability = 0.999999;  // keep every track undecided
    cfg.max_log_ratio = 0.5;
    reid::FaceIdentifier id(cfg);
    for (int p = 0; p < 4; ++p) id.AddKnown({p + 1, "", f.Several(p, 2)});
    for (int t = 0; t < 3; ++t)
        for (int k = 0; k < 2; ++k) id.Observe(static_cast<reid::TrackKey>(t), f.Of(t));
    std::map<reid::IdentityId, double> column;
    for (int t = 0; t < 3; ++t) {
        const auto row = id.Posterior(static_cast<reid::TrackKey>(t));
        ASSERT_EQ(row.size(), 5u);
        double sum = 0, best = 0;
        reid::IdentityId best_id = -1;
        for (const auto& [j, p] : row) {
            EXPECT_GE(p, 0.0);
            sum += p;
            column[j] += p;
            if (p > best) best = p, best_id = j;
        }
        EXPECT_NEAR(sum, 1.0, 1e-9);
        EXPECT_EQ(best_id, t + 1) << "track " << t;
    }
    for (const auto& [j, s] : column) {
        if (j != 0) {
            EXPECT_LE(s, 1.0 + 1e-6);
        }
    }
}

TEST(FaceIdentifier, TwoTracksOfOnePersonShareOneColumn) {
    // Sinkhorn: a column sums to at most 1, so two tracks with identical evidence for one
    // identity cannot both be it; neither passes 0.95.
    Faces f(2);
    reid::FaceIdentifierConfig cfg;
    cfg.max_log_ratio = 3.0;
    reid::FaceIdentifier id(cfg);
    id.AddKnown({1, "", f.Several(0, 3)});
    id.AddKnown({2, "", f.Several(1, 3)});
    const FaceEmbedding face = f.Of(0);
    id.Observe(10, face);
    id.Observe(11, face);
    const auto a = id.Posterior(10), b = id.Posterior(11);
    ASSERT_EQ(a.size(), 3u);
    ASSERT_EQ(b.size(), 3u);
    EXPECT_NEAR(a[1].second, b[1].second, 1e-9);
    EXPECT_LE(a[1].second + b[1].second, 1.0 + 1e-9);
}

TEST(FaceIdentifier, BaselinesDecideAtTheirFixedFaceCounts) {
    Faces f(2);
    for (const auto method : {IdentifyMethod::kMajorityVote, IdentifyMethod::kNearestNeighbour}) {
        reid::FaceIdentifierConfig cfg;
        cfg.method = method;
        cfg.vote_faces = 4;
        reid::FaceIdentifier id(cfg);
        id.AddKnown({1, "", f.Several(0, 3)});
        id.AddKnown({2, "", f.Several(1, 3)});
        reid::TrackIdentity r;
        std::size_t n = 0;
        while (r.state == State::kUndecided && n < 10) r = id.Observe(5, f.Of(1)), ++n;
        EXPECT_EQ(n, method == IdentifyMethod::kMajorityVote ? 4u : 1u) << reid::MethodName(method);
        EXPECT_EQ(r.identity, 2) << reid::MethodName(method);
    }
}

TEST(FaceIdentifier, BadFacesAndIdentitiesAreRefusedOrIgnored) {
    Faces f(1);
    reid::FaceIdentifier id;
    EXPECT_THROW(id.AddKnown({0, "", f.Several(0, 1)}), Error);
    EXPECT_THROW(id.AddKnown({1, "", {}}), Error);
    FaceEmbedding nan = f.Of(0);
    nan[3] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(id.AddKnown({1, "", {nan}}), Error);
    EXPECT_EQ(id.Observe(1, nan).state, State::kUndecided);
    EXPECT_EQ(id.rejected_faces(), 1u);
    id.AddKnown({1, "a", f.Several(0, 2)});
    id.Observe(2, f.Of(0));
    id.Observe(2, f.Of(0));
    ASSERT_EQ(id.Identity(2)->identity, 1);
    EXPECT_THROW(id.AddKnown({1, "b", f.Several(0, 1)}), Error);  // held
    EXPECT_FALSE(id.Forget(1));
    id.EndTrack(2);
    EXPECT_TRUE(id.Forget(1));
    EXPECT_TRUE(id.known().empty());
    id.EndTrack(999);  // unknown: ignored
    reid::FaceIdentifierConfig bad;
    bad.accept_probability = 0.3;
    EXPECT_THROW(reid::FaceIdentifier{bad}, Error);
}

TEST(FaceLikelihood, FitSeparatesSameFromDifferent) {
    Faces f(5);
    std::vector<std::vector<FaceEmbedding>> ids;
    for (int p = 0; p < 5; ++p) ids.push_back(f.Several(p, 6));
    const auto fit = reid::FitFaceLikelihood(ids);
    EXPECT_EQ(fit.same.size(), 5u * 15u);
    EXPECT_EQ(fit.different.size(), 10u * 36u);
    EXPECT_NEAR(fit.likelihood.same.Mean(), 0.40, 0.05);
    EXPECT_NEAR(fit.likelihood.different.Mean(), 0.85, 0.08);
    const double b = fit.likelihood.Boundary();
    EXPECT_GT(b, 0.45);
    EXPECT_LT(b, 0.80);
    EXPECT_GT(fit.likelihood.LogRatio(0.3), 0);
    EXPECT_LT(fit.likelihood.LogRatio(1.0), 0);
    EXPECT_THROW(reid::FitFaceLikelihood({f.Several(0, 3)}), Error);
    EXPECT_THROW(reid::FitFaceLikelihood({f.Several(0, 1), f.Several(1, 1)}), Error);
}

TEST(ReidSequences, EveryTrackIsCountedOnceAndSeparatedPeopleAreRecovered) {
    Faces f(6);
    std::vector<std::vector<FaceEmbedding>> people;
    for (int p = 0; p < 5; ++p) people.push_back(f.Several(p, 5));
    const std::vector<std::vector<FaceEmbedding>> strangers = {f.Several(5, 1)};
    eval::ReidSequenceConfig c;
    c.sequences = 20;
    const auto scores = eval::RunReidSequences(people, eval::TableMethods(reid::FaceLikelihood{}), c, strangers);
    ASSERT_EQ(scores.size(), 3u);
    for (const auto& s : scores) {
        // 5 people x 3 visits (5 photos split 2/2/1) per sequence.
        EXPECT_EQ(s.tracks, 20u * 15u) << s.method;
        EXPECT_EQ(s.success + s.failure + s.duplicate + s.undecided + s.first_right, s.tracks) << s.method;
        EXPECT_LE(s.success, s.returns) << s.method;
    }
    EXPECT_EQ(scores[0].failure, 0u);
    EXPECT_GT(scores[0].recover_rate(), 0.9);
    EXPECT_EQ(scores[1].reid_faces.mean, 5.0);  // the vote decides at 5 faces
    EXPECT_THROW(eval::RunReidSequences({people[0]}, eval::TableMethods({}), c), Error);
}

TEST(FaceLikelihood, FileRoundTripAndBadFiles) {
    Faces f(3);
    const auto fit = reid::FitFaceLikelihood({f.Several(0, 4), f.Several(1, 4), f.Several(2, 4)});
    const auto dir = std::filesystem::temp_directory_path();
    const auto file = dir / "percept-likelihood-test.json";
    reid::WriteFaceLikelihood(file, fit, "synthetic");
    const auto back = reid::ReadFaceLikelihood(file);
    EXPECT_DOUBLE_EQ(back.same.location, fit.likelihood.same.location);
    EXPECT_DOUBLE_EQ(back.different.shape, fit.likelihood.different.shape);
    const auto write = [&](const std::string& text) { std::ofstream(file) << text; };
    write("{\"format\": \"percept-face-likelihood\", \"descriptor\": \"openface\"}");
    EXPECT_THROW(reid::ReadFaceLikelihood(file), Error);
    write("{\"format\": \"percept-face-likelihood\", \"descriptor\": \"" + std::string(reid::kFaceDescriptorName) +
          "\", \"same\": {\"location\": 0.4, \"scale\": -1, \"shape\": 0}, \"different\": {\"location\": 0.8, "
          "\"scale\": 0.1, \"shape\": 0}}");
    EXPECT_THROW(reid::ReadFaceLikelihood(file), Error);
    write("{\"format\": \"percept-face-likelihood\", \"descriptor\": \"" + std::string(reid::kFaceDescriptorName) +
          "\", \"same\": {\"location\": 0.9, \"scale\": 0.1, \"shape\": 0}, \"different\": {\"location\": 0.4, "
          "\"scale\": 0.1, \"shape\": 0}}");
    EXPECT_THROW(reid::ReadFaceLikelihood(file), Error);  // same farther than different
    write("{\"format\": ");
    EXPECT_THROW(reid::ReadFaceLikelihood(file), Error);
    std::filesystem::remove(file);
    EXPECT_THROW(reid::ReadFaceLikelihood(file), Error);
}

}  // namespace
}  // namespace percept::test
