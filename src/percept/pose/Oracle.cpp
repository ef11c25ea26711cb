#include "percept/pose/Oracle.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace percept::pose {

struct OracleEstimator::Impl {
    std::mt19937_64 rng;
    const CameraTruthFrame* truth = nullptr;
    int width = 0, height = 0;
};

OracleEstimator::OracleEstimator(OracleConfig config)
    : config_(config), impl_(std::make_unique<Impl>()) {
    PERCEPT_ENSURE(config_.pixel_sigma_px >= 0 && config_.occluded_sigma_px >= 0,
                   "oracle: noise sigmas must be >= 0");
    for (double p : {config_.miss_probability, config_.occluded_report_probability, config_.swap_probability})
        PERCEPT_ENSURE(p >= 0 && p <= 1, "oracle: probabilities must be in [0, 1], got {}", p);
    PERCEPT_ENSURE(config_.false_detections_per_frame >= 0, "oracle: false detection rate must be >= 0");
    for (double p : {config_.gross_error_probability, config_.person_miss_probability})
        PERCEPT_ENSURE(p >= 0 && p <= 1, "oracle: probabilities must be in [0, 1], got {}", p);
    for (double r : config_.relative_sigma)
        PERCEPT_ENSURE(r >= 0 && r < 1, "oracle: relative_sigma values must be in [0, 1), got {}", r);
    PERCEPT_ENSURE(config_.gross_error_rel >= 0 && config_.gross_error_rel < 10, "oracle: gross_error_rel must be in [0, 10)");
    impl_->rng.seed(config_.seed);
}

OracleEstimator::~OracleEstimator() = default;

void OracleEstimator::SetTruth(const CameraTruthFrame& truth, int width, int height) {
    impl_->truth = &truth;
    impl_->width = width;
    impl_->height = height;
}

std::vector<Skeleton2D> OracleEstimator::Estimate(const ColorImage&) {
    PERCEPT_ENSURE(impl_->truth != nullptr, "oracle pose estimator: no ground truth was set for this frame");
    const CameraTruthFrame* t = impl_->truth;
    impl_->truth = nullptr;  // one frame's truth answers one call
    return Detect(*t, impl_->width, impl_->height);
}

std::vector<Skeleton2D> OracleEstimator::Detect(const CameraTruthFrame& truth, int width, int height) {
    auto& rng = impl_->rng;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1.0);
    const OracleConfig& c = config_;
    auto inside = [&](const Eigen::Vector2d& p) {
        return p.x() >= -0.5 && p.y() >= -0.5 && p.x() < width - 0.5 && p.y() < height - 0.5;
    };
    bool relative = false;
    for (double r : c.relative_sigma) relative = relative || r > 0;
    auto corrupt = [&](const PersonProjection& person, const Eigen::Vector2d& shift) {
        Skeleton2D s;
        s.id = person.id;
        const bool swap = u(rng) < c.swap_probability;
        // The person's size: the height of the box of the projected body joints.
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (int j = Index(Joint::kLeftShoulder); j <= Index(Joint::kRightAnkle); ++j)
            if (person.joints[j].state != JointProjection::kOutside || person.joints[j].depth_m > 0) {
                lo = std::min(lo, person.joints[j].pixel.y());
                hi = std::max(hi, person.joints[j].pixel.y());
            }
        const double size = hi > lo ? hi - lo : 0.0;
        for (int j = 0; j < kNumCocoJoints; ++j) {
            const JointProjection& p = person.joints[j];
            const int dst = swap ? Index(Mirror(static_cast<Joint>(j))) : j;
            Joint2D& o = s.joints[dst];
            double sigma = c.pixel_sigma_px;
            float score = c.visible_score;
            if (p.state == JointProjection::kVisible) {
                if (u(rng) < c.miss_probability) continue;
            } else if (p.state == JointProjection::kOccluded) {
                if (u(rng) >= c.occluded_report_probability) continue;
                sigma = c.occluded_sigma_px;
                score = c.occluded_score;
            } else {
                continue;
            }
            if (relative) sigma = std::hypot(sigma, c.relative_sigma[static_cast<std::size_t>(j)] * size);
            o.pixel = p.pixel + shift + sigma * Eigen::Vector2d(g(rng), g(rng));
            if (c.gross_error_probability > 0 && u(rng) < c.gross_error_probability) {
                const double a = 2 * M_PI * u(rng);
                o.pixel += c.gross_error_rel * size * Eigen::Vector2d(std::cos(a), std::sin(a));
            }
            if (!inside(o.pixel)) continue;
            o.score = score;
            o.valid = true;
        }
        s.DeriveChest();
        int n = 0;
        float sum = 0;
        for (int j = 0; j < kNumCocoJoints; ++j)
            if (s.joints[j].valid) ++n, sum += s.joints[j].score;
        s.score = sum / kNumCocoJoints;
        return std::make_pair(s, n);
    };
    std::vector<Skeleton2D> out;
    for (const PersonProjection& person : truth.people) {
        if (c.person_miss_probability > 0 && u(rng) < c.person_miss_probability) continue;
        auto [s, n] = corrupt(person, Eigen::Vector2d::Zero());
        if (n >= c.min_joints) out.push_back(s);
    }
    // Phantoms: a real person's joints moved somewhere else in the image (a plausible false
    // positive of a CNN: a poster, a reflection), with no identity.
    std::poisson_distribution<int> phantoms(c.false_detections_per_frame);
    const int k = truth.people.empty() ? 0 : phantoms(rng);
    for (int i = 0; i < k; ++i) {
        const auto& src = truth.people[static_cast<std::size_t>(u(rng) * truth.people.size()) % truth.people.size()];
        const Eigen::Vector2d shift((u(rng) - 0.5) * width, (u(rng) - 0.5) * height * 0.3);
        auto [s, n] = corrupt(src, shift);
        s.id = -1;
        if (n >= c.min_joints) out.push_back(s);
    }
    return out;
}

}  // namespace percept::pose
