#include "percept/fusion/DepthSkeleton.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace percept::fusion {

std::string_view ToString(DepthSkeletonStatus s) {
    switch (s) {
        case DepthSkeletonStatus::kOk: return "ok";
        case DepthSkeletonStatus::kNoPoints: return "too few person points";
        case DepthSkeletonStatus::kNoFrontalView: return "no frontal view";
        case DepthSkeletonStatus::kEmptyImage: return "empty virtual image";
        case DepthSkeletonStatus::kTooFewJoints: return "too few joints";
        case DepthSkeletonStatus::kNotOnePerson: return "not one person (footprint too wide)";
    }
    return "?";
}

std::vector<std::vector<Eigen::Vector3f>> MaskedPoints(const PointCloud& cloud, const LabelImage& mask, std::size_t people) {
    std::vector<std::vector<Eigen::Vector3f>> out(people);
    if (mask.size() != cloud.size()) return out;
    for (std::size_t i = 0; i < mask.size(); ++i) {
        const std::size_t l = mask.data()[i];
        if (l > 0 && l <= people && cloud.IsValid(i)) out[l - 1].push_back(cloud.Point(i));
    }
    return out;
}

DepthSkeletonEstimator::DepthSkeletonEstimator(std::shared_ptr<const BodyPartForest> forest, DepthSkeletonConfig config)
    : forest_(std::move(forest)), config_(config) {
    PERCEPT_ENSURE(forest_ && !forest_->empty(), "the depth-only skeleton needs a body-part forest");
    PERCEPT_ENSURE(config_.stride >= 1 && config_.stride <= 8, "stride must be in [1, 8], not {}", config_.stride);
    PERCEPT_ENSURE(config_.view.distance_m > 0.5 && config_.view.distance_m < 9, "view distance_m must be in (0.5, 9) m");
    PERCEPT_ENSURE(config_.view.hole_fill_px >= 0 && config_.view.hole_fill_px <= 20, "hole_fill_px must be in [0, 20]");
    config_.view.far_m = forest_->far_m();
    if (config_.use_forest_offsets) config_.joints.offsets = forest_->joint_offsets();
}

void DepthSkeletonEstimator::LabelAndJoints(DepthSkeletonResult& r) const {
    if (r.image.empty()) {
        r.status = DepthSkeletonStatus::kEmptyImage;
        return;
    }
    const float fx = static_cast<float>(r.intrinsics.fx()), fy = static_cast<float>(r.intrinsics.fy());
    const int w = r.image.depth.width();
    if (r.flipped) {  // seen from behind: the forest sees the mirror image, the labels come back
        FlipHorizontal(r.image.depth);
        const std::array<int, 4> mirrored{w - 1 - r.image.x1, r.image.y0, w - 1 - r.image.x0, r.image.y1};
        forest_->Classify(r.image.depth, fx, fy, r.labels, &r.confidence, config_.stride, &mirrored);
        FlipHorizontal(r.image.depth);
        FlipHorizontal(r.labels);
        FlipHorizontal(r.confidence);
    } else {
        const std::array<int, 4> box{r.image.x0, r.image.y0, r.image.x1, r.image.y1};
        forest_->Classify(r.image.depth, fx, fy, r.labels, &r.confidence, config_.stride, &box);
    }
    r.skeleton = EstimateJoints(r.image.depth, r.labels, &r.confidence, r.intrinsics, r.T_world_image, forest_->far_m(),
                                config_.joints, &r.joints);
    r.skeleton.DropNonFiniteJoints(true);
    if (r.skeleton.CountValid() < config_.min_joints) {
        r.status = DepthSkeletonStatus::kTooFewJoints;
        for (auto& j : r.skeleton.joints) j.valid = false;
        return;
    }
    r.status = DepthSkeletonStatus::kOk;
}

DepthSkeletonResult DepthSkeletonEstimator::EstimateFused(std::span<const PersonView> views, const FacingHints& hints,
                                                          std::size_t reference) const {
    DepthSkeletonResult r;
    if (views.empty()) return r;
    reference = std::min(reference, views.size() - 1);
    // Eq. 3.1-3.2: every view's points in the world frame; the reference first.
    std::vector<std::size_t> order{reference};
    for (std::size_t i = 0; i < views.size(); ++i)
        if (i != reference) order.push_back(i);
    std::vector<std::vector<Eigen::Vector3f>> world(order.size());
    std::vector<Eigen::Vector2d> centre(order.size(), Eigen::Vector2d::Zero()), centres;
    for (std::size_t k = 0; k < order.size(); ++k) {
        const PersonView& v = views[order[k]];
        auto& w = world[k];
        w.reserve(v.points_cam.size());
        const Eigen::Matrix3f R = v.T_world_cam.linear().cast<float>();
        const Eigen::Vector3f t = v.T_world_cam.translation().cast<float>();
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const auto& p : v.points_cam)
            if (p.allFinite()) {
                w.push_back(R * p + t);
                c += w.back().head<2>().cast<double>();
            }
        if (!w.empty()) centres.push_back(centre[k] = c / static_cast<double>(w.size()));
    }
    // The median of the views' centres (per axis): a view far from it holds someone else.
    Eigen::Vector2d median = Eigen::Vector2d::Zero();
    if (!centres.empty())
        for (int a = 0; a < 2; ++a) {
            std::vector<double> v;
            for (const auto& c : centres) v.push_back(c[a]);
            std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
            median[a] = v[v.size() / 2];
        }
    std::vector<Eigen::Vector3f> fused;
    std::vector<Eigen::Vector3d> cameras;  // where the views used were taken from
    std::optional<IcpTarget> target;  // Eq. 3.3: the first view used is the target of the others
    for (std::size_t k = 0; k < order.size(); ++k) {
        auto& w = world[k];
        if (static_cast<int>(w.size()) < config_.min_points / 4) continue;  // this view barely sees the person
        if ((centre[k] - median).norm() > config_.max_view_offset_m) {
            ++r.views_left_out;
            continue;
        }
        ++r.cameras;
        cameras.push_back(views[order[k]].T_world_cam.translation());
        if (!fused.empty() && config_.icp_enabled) {  // Eq. 3.3: T_ICP onto the reference view
            if (!target) target.emplace(fused, config_.icp);
            IcpResult icp = AlignIcp(w, *target, config_.icp);
            if (icp.accepted()) {
                ++r.icp_accepted;
                const Eigen::Matrix3f Ri = icp.T_target_source.linear().cast<float>();
                const Eigen::Vector3f ti = icp.T_target_source.translation().cast<float>();
                for (auto& p : w) p = Ri * p + ti;
            } else {
                ++r.icp_refused;
            }
            r.icp.push_back(icp);
        }
        fused.insert(fused.end(), w.begin(), w.end());
    }
    r.single_view = r.cameras == 1;
    if (static_cast<int>(fused.size()) < config_.min_points) {
        r.status = DepthSkeletonStatus::kNoPoints;
        return r;
    }
    auto frontal = FrontalTransform(fused, hints, config_.view);
    if (!frontal) {
        r.status = DepthSkeletonStatus::kNoFrontalView;
        return r;
    }
    r.frontal = *frontal;
    if (r.frontal.major_sigma_m > config_.max_footprint_sigma_m) {
        r.status = DepthSkeletonStatus::kNotOnePerson;
        return r;
    }
    const Intrinsics& ref = views[reference].intrinsics;
    r.intrinsics = Intrinsics(ref.width(), ref.height(), ref.fx(), ref.fy(), ref.cx(), ref.cy());
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& p : fused) centroid += p.cast<double>();
    centroid /= static_cast<double>(fused.size());
    auto render = [&](DepthSkeletonResult& x) {
        // Every camera behind the person: they saw only the back, so the virtual camera looks at
        // the back too and the forest sees its mirror image, as a single view of a back.
        x.flipped = config_.back_views && x.frontal.cue != FacingCue::kNone && !cameras.empty() &&
                    std::all_of(cameras.begin(), cameras.end(),
                                [&](const Eigen::Vector3d& c) { return SeenFromBehind(x.frontal.facing, centroid, c); });
        Isometry3d vcam = VirtualCameraPose(config_.view);
        if (x.flipped) vcam = Isometry3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())) * vcam;
        x.T_world_image = x.frontal.T_frontal_world.inverse() * vcam;
        RenderDepth(fused, {}, x.intrinsics, x.T_world_image.inverse(), config_.view, x.image);
        LabelAndJoints(x);
    };
    render(r);
    if (r.ok() && config_.refine_facing_deg > 0) {
        // The person's left, from the joints the forest gave: left = up x facing.
        Eigen::Vector2d left = Eigen::Vector2d::Zero();
        int pairs = 0;
        for (const auto& [a, b] : {std::pair{Joint::kLeftShoulder, Joint::kRightShoulder}, std::pair{Joint::kLeftHip, Joint::kRightHip}}) {
            const Joint3D &ja = r.skeleton[a], &jb = r.skeleton[b];
            if (ja.valid && jb.valid) left += (ja.position - jb.position).head<2>(), ++pairs;
        }
        if (pairs > 0 && left.norm() > 0.05) {
            const Eigen::Vector2d f = Eigen::Vector2d(left.y(), -left.x()).normalized();
            const Eigen::Vector2d& g = r.frontal.facing;
            const double delta = std::atan2(g.x() * f.y() - g.y() * f.x(), g.dot(f)) * 180.0 / M_PI;
            if (std::abs(delta) > config_.refine_facing_deg && std::abs(delta) < 90.0) {
                FacingHints h;
                h.velocity = f;
                h.min_speed_mps = 0.5;
                h.direction_from_cue = true;
                if (auto again = FrontalTransform(fused, h, config_.view)) {
                    DepthSkeletonResult x = r;
                    x.frontal = *again;
                    x.frontal.cue = r.frontal.cue;
                    x.facing_refined = true;
                    render(x);
                    if (x.ok()) r = std::move(x);
                }
            }
        }
    }
    return r;
}

DepthSkeletonResult DepthSkeletonEstimator::EstimateSingle(const PersonView& v, const FacingHints& hints) const {
    DepthSkeletonResult r;
    r.single_view = true;
    std::size_t n = 0;
    std::vector<Eigen::Vector3f> w;
    for (const auto& p : v.points_cam)
        if (p.allFinite()) {
            ++n;
            w.push_back((v.T_world_cam * p.cast<double>()).cast<float>());
        }
    if (static_cast<int>(n) < config_.min_points) {
        r.status = DepthSkeletonStatus::kNoPoints;
        return r;
    }
    r.cameras = 1;
    if (auto f = FrontalTransform(w, hints, config_.view)) {  // the facing: flip or not, and the joint offsets
        r.frontal = *f;
        if (f->major_sigma_m > config_.max_footprint_sigma_m) {
            r.status = DepthSkeletonStatus::kNotOnePerson;
            return r;
        }
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (const auto& p : w) centroid += p.cast<double>();
        centroid /= static_cast<double>(w.size());
        r.flipped = f->cue != FacingCue::kNone && SeenFromBehind(f->facing, centroid, v.T_world_cam.translation());
    }
    r.intrinsics = Intrinsics(v.intrinsics.width(), v.intrinsics.height(), v.intrinsics.fx(), v.intrinsics.fy(),
                              v.intrinsics.cx(), v.intrinsics.cy());
    r.T_world_image = v.T_world_cam;
    VirtualViewConfig view = config_.view;
    view.hole_fill_px = 0;  // the camera's own image has no splatting holes
    RenderDepth(v.points_cam, {}, r.intrinsics, Isometry3d::Identity(), view, r.image);
    LabelAndJoints(r);
    return r;
}

DepthSkeletonResult DepthSkeletonEstimator::EstimateWholeImage(const DepthImageF& depth, const Intrinsics& K,
                                                               const Isometry3d& T_world_cam, const std::array<int, 4>& window,
                                                               const FacingHints& hints) const {
    DepthSkeletonResult r;
    r.single_view = true;
    r.cameras = 1;
    r.intrinsics = Intrinsics(K.width(), K.height(), K.fx(), K.fy(), K.cx(), K.cy());
    r.T_world_image = T_world_cam;
    r.image.depth = depth;
    r.image.labels.Resize(depth.width(), depth.height());
    r.image.labels.Fill(0);
    const float far = forest_->far_m();
    for (std::size_t i = 0; i < r.image.depth.size(); ++i) {
        float& d = r.image.depth.data()[i];
        if (!(d > 0 && d < far)) d = far;
    }
    r.image.x0 = std::max(0, window[0]), r.image.y0 = std::max(0, window[1]);
    r.image.x1 = std::min(depth.width() - 1, window[2]), r.image.y1 = std::min(depth.height() - 1, window[3]);
    if (r.image.empty()) {
        r.status = DepthSkeletonStatus::kEmptyImage;
        return r;
    }
    // The forest sees the whole image (no background removal); joints come from the window only,
    // so only the window's pixels are labelled.
    const std::array<int, 4> win{r.image.x0, r.image.y0, r.image.x1, r.image.y1};
    forest_->Classify(r.image.depth, static_cast<float>(K.fx()), static_cast<float>(K.fy()), r.labels, &r.confidence,
                      config_.stride, &win);
    std::vector<Eigen::Vector3f> w;
    for (int y = r.image.y0; y <= r.image.y1; ++y)
        for (int x = r.image.x0; x <= r.image.x1; ++x) {
            const float d = r.image.depth(x, y);
            if (d < far) w.push_back((T_world_cam * r.intrinsics.Unproject({double(x), double(y)}, d)).cast<float>());
        }
    if (auto f = FrontalTransform(w, hints, config_.view)) r.frontal = *f;
    r.skeleton = EstimateJoints(r.image.depth, r.labels, &r.confidence, r.intrinsics, r.T_world_image, far, config_.joints,
                                &r.joints);
    r.skeleton.DropNonFiniteJoints(true);
    r.status = r.skeleton.CountValid() >= config_.min_joints ? DepthSkeletonStatus::kOk : DepthSkeletonStatus::kTooFewJoints;
    if (!r.ok())
        for (auto& j : r.skeleton.joints) j.valid = false;
    return r;
}

}  // namespace percept::fusion
