#include "percept/fusion/Joints.hpp"

#include "percept/core/UnionFind.hpp"
#include "percept/fusion/BodyParts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace percept::fusion {
namespace {

struct Blob {
    int label = 0;
    std::vector<int> points;  // indices into the point list
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double confidence = 0;
};

// The blob tree: each part's parent and the largest centroid distance to it for a 1.75 m person.
struct TreeEdge {
    Part part, parent;
    double reach_m;
};
constexpr TreeEdge kTree[] = {
    {Part::kHeadLeft, Part::kNeck, 0.40},       {Part::kHeadRight, Part::kNeck, 0.40},
    {Part::kChestLeft, Part::kNeck, 0.40},      {Part::kChestRight, Part::kNeck, 0.40},
    {Part::kUpperArmLeft, Part::kChestLeft, 0.45}, {Part::kUpperArmRight, Part::kChestRight, 0.45},
    {Part::kElbowLeft, Part::kUpperArmLeft, 0.35}, {Part::kElbowRight, Part::kUpperArmRight, 0.35},
    {Part::kForearmLeft, Part::kElbowLeft, 0.35},  {Part::kForearmRight, Part::kElbowRight, 0.35},
    {Part::kHandLeft, Part::kForearmLeft, 0.35},   {Part::kHandRight, Part::kForearmRight, 0.35},
    {Part::kHipLeft, Part::kChestLeft, 0.60},      {Part::kHipRight, Part::kChestRight, 0.60},
    {Part::kThighLeft, Part::kHipLeft, 0.50},      {Part::kThighRight, Part::kHipRight, 0.50},
    {Part::kKneeLeft, Part::kThighLeft, 0.45},     {Part::kKneeRight, Part::kThighRight, 0.45},
    {Part::kShinLeft, Part::kKneeLeft, 0.40},      {Part::kShinRight, Part::kKneeRight, 0.40},
    {Part::kFootLeft, Part::kShinLeft, 0.40},      {Part::kFootRight, Part::kShinRight, 0.40},
};

int L(Part p) { return static_cast<int>(p); }

}  // namespace

Eigen::Vector3d HorizontalRay(const Eigen::Vector3d& eye, const Eigen::Vector3d& point) {
    Eigen::Vector3d d = point - eye;
    d.z() = 0;
    const double n = d.norm();
    return n > 1e-9 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero();
}

namespace {

}  // namespace

Skeleton3D EstimateJoints(const DepthImageF& depth, const LabelImage& labels, const Image<float>* confidence,
                          const Intrinsics& K, const Isometry3d& T_world_cam, float far_m,
                          const JointEstimatorConfig& c, JointStats* stats) {
    Skeleton3D sk;
    JointStats st;
    const int w = depth.width(), h = depth.height();
    if (w == 0 || labels.width() != w || labels.height() != h) {
        if (stats) *stats = st;
        return sk;
    }
    // A majority filter over (2 smooth_px + 1)² first: the forest's labels are speckled, and a
    // speckle splits blobs and moves limb ends.
    LabelImage smoothed;
    const LabelImage* lab = &labels;
    if (c.smooth_px > 0) {
        smoothed = labels;
        const int r = c.smooth_px;
        std::array<int, kNumLabels> votes{};
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (labels(x, y) == 0) continue;
                votes.fill(0);
                for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy)
                    for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) ++votes[labels(xx, yy)];
                votes[0] = 0;
                smoothed(x, y) = static_cast<std::uint8_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
            }
        lab = &smoothed;
    }
    const LabelImage& L_ = *lab;
    // Foreground pixels as world points.
    std::vector<int> pixel_point(static_cast<std::size_t>(w) * h, -1);
    std::vector<Eigen::Vector3d> pts;
    std::vector<float> cam_z;
    std::vector<int> pt_pixel;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float d = depth(x, y);
            const int l = L_(x, y);
            if (!(d > 0 && d < far_m) || l <= 0 || l >= kNumLabels) continue;
            pixel_point[static_cast<std::size_t>(y) * w + x] = static_cast<int>(pts.size());
            const Eigen::Vector3d pc((x - K.cx()) * d / K.fx(), (y - K.cy()) * d / K.fy(), d);
            pts.push_back(T_world_cam * pc);
            cam_z.push_back(d);
            pt_pixel.push_back(y * w + x);
        }
    if (pts.empty()) {
        if (stats) *stats = st;
        return sk;
    }
    // Blobs: 8-connected pixels of one label without a depth step.
    UnionFind uf;
    uf.Reset(pts.size());
    const int dx[] = {1, -1, 0, 1}, dy[] = {0, 1, 1, 1};
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const int x = pt_pixel[i] % w, y = pt_pixel[i] / w;
        for (int k = 0; k < 4; ++k) {
            const int nx = x + dx[k], ny = y + dy[k];
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const int j = pixel_point[static_cast<std::size_t>(ny) * w + nx];
            if (j < 0 || L_(nx, ny) != L_(x, y)) continue;
            if (std::abs(cam_z[i] - cam_z[static_cast<std::size_t>(j)]) > c.neighbour_step_m) continue;
            uf.Unite(static_cast<int>(i), j);
        }
    }
    std::vector<Blob> blobs;
    std::vector<int> root_blob(pts.size(), -1);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const std::size_t r = static_cast<std::size_t>(uf.Find(static_cast<int>(i)));
        if (root_blob[r] < 0) {
            root_blob[r] = static_cast<int>(blobs.size());
            blobs.emplace_back();
            blobs.back().label = L_.data()[pt_pixel[i]];
        }
        Blob& b = blobs[static_cast<std::size_t>(root_blob[r])];
        b.points.push_back(static_cast<int>(i));
        b.centroid += pts[i];
        if (confidence) b.confidence += confidence->data()[pt_pixel[i]];
    }
    std::vector<std::vector<int>> by_label(kNumLabels);
    for (std::size_t b = 0; b < blobs.size(); ++b) {
        Blob& bl = blobs[b];
        const double n = static_cast<double>(bl.points.size());
        bl.centroid /= n;
        bl.confidence = confidence ? bl.confidence / n : 0.5;
        if (static_cast<int>(bl.points.size()) >= c.min_blob_pixels) by_label[static_cast<std::size_t>(bl.label)].push_back(static_cast<int>(b));
    }
    st.blobs = static_cast<int>(blobs.size());
    // The person's height scales the reach of the tree's edges.
    double top = -1e9;
    for (const auto& p : pts) top = std::max(top, p.z());
    const double scale = std::clamp(top / 1.75, 0.6, 1.3);
    // The tree from the neck: the largest neck blob is the root.
    std::array<int, kNumLabels> chosen;
    chosen.fill(-1);
    const auto largest = [&](int label) {
        int best = -1;
        for (int b : by_label[static_cast<std::size_t>(label)])
            if (best < 0 || blobs[static_cast<std::size_t>(b)].points.size() > blobs[static_cast<std::size_t>(best)].points.size()) best = b;
        return best;
    };
    chosen[static_cast<std::size_t>(L(Part::kNeck))] = largest(L(Part::kNeck));
    std::array<double, kNumLabels> reach_to_anchor{};  // accumulated reach when the parent is missing
    for (const auto& e : kTree) {
        int parent = L(e.parent);
        double reach = e.reach_m * scale;
        // Skip missing ancestors, adding their reach.
        while (chosen[static_cast<std::size_t>(parent)] < 0 && parent != L(Part::kNeck)) {
            reach += reach_to_anchor[static_cast<std::size_t>(parent)];
            bool found = false;
            for (const auto& pe : kTree)
                if (L(pe.part) == parent) {
                    parent = L(pe.parent);
                    found = true;
                    break;
                }
            if (!found) break;
        }
        reach_to_anchor[static_cast<std::size_t>(L(e.part))] = e.reach_m * scale;
        const int anchor = chosen[static_cast<std::size_t>(parent)];
        int best = -1;
        for (int b : by_label[static_cast<std::size_t>(L(e.part))]) {
            const Blob& bl = blobs[static_cast<std::size_t>(b)];
            if (anchor >= 0 && (bl.centroid - blobs[static_cast<std::size_t>(anchor)].centroid).norm() > reach) continue;
            if (best < 0 || bl.points.size() > blobs[static_cast<std::size_t>(best)].points.size()) best = b;
        }
        chosen[static_cast<std::size_t>(L(e.part))] = best;
    }
    for (int l = 1; l < kNumLabels; ++l) st.parts_found += chosen[static_cast<std::size_t>(l)] >= 0;

    const Eigen::Vector3d eye = T_world_cam.translation();
    const auto set = [&](Joint j, const std::vector<int>& members, double conf, bool fallback) {
        if (members.empty()) return;
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int i : members) mean += pts[static_cast<std::size_t>(i)];
        mean /= static_cast<double>(members.size());
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (int i : members) {
            const Eigen::Vector3d q = pts[static_cast<std::size_t>(i)] - mean;
            cov += q * q.transpose();
        }
        cov /= static_cast<double>(members.size());
        Joint3D& out = sk[j];
        const auto& o = c.offsets[static_cast<std::size_t>(Index(j))];
        out.position = mean + o[0] * HorizontalRay(eye, mean) + o[1] * Eigen::Vector3d::UnitZ();
        out.covariance = c.base_sigma_m * c.base_sigma_m * Eigen::Matrix3d::Identity() + 0.25 * cov;
        if (fallback) out.covariance *= 4.0;
        out.confidence = static_cast<float>(std::clamp(conf, 0.0, 1.0));
        out.valid = out.position.allFinite();
        st.joints += out.valid;
        st.fallbacks += fallback && out.valid;
    };
    const auto blob = [&](Part p) -> const Blob* {
        const int b = chosen[static_cast<std::size_t>(L(p))];
        return b >= 0 ? &blobs[static_cast<std::size_t>(b)] : nullptr;
    };
    const auto farthest = [&](const Blob* b, const Eigen::Vector3d& from) {
        std::vector<int> out;
        if (!b) return out;
        double best = -1;
        for (int i : b->points) {
            const double d = (pts[static_cast<std::size_t>(i)] - from).squaredNorm();
            if (d > best) best = d, out.assign(1, i);
        }
        return out;
    };
    // A limb's end away from `from`: its points within limb_end_m of its point farthest from it.
    const auto end_of = [&](const Blob* b, const Eigen::Vector3d& from) {
        std::vector<int> out;
        const std::vector<int> far = farthest(b, from);
        if (far.empty()) return out;
        const Eigen::Vector3d e = pts[static_cast<std::size_t>(far[0])];
        for (int i : b->points)
            if ((pts[static_cast<std::size_t>(i)] - e).norm() < c.limb_end_m) out.push_back(i);
        return out;
    };
    for (int side = 0; side < 2; ++side) {
        const bool left = side == 0;
        const auto pick = [&](Part lp, Part rp) { return left ? lp : rp; };
        const Joint shoulder = left ? Joint::kLeftShoulder : Joint::kRightShoulder;
        const Joint elbow = left ? Joint::kLeftElbow : Joint::kRightElbow;
        const Joint wrist = left ? Joint::kLeftWrist : Joint::kRightWrist;
        const Joint hip = left ? Joint::kLeftHip : Joint::kRightHip;
        const Joint knee = left ? Joint::kLeftKnee : Joint::kRightKnee;
        const Joint ankle = left ? Joint::kLeftAnkle : Joint::kRightAnkle;
        const Blob* upper = blob(pick(Part::kUpperArmLeft, Part::kUpperArmRight));
        const Blob* eb = blob(pick(Part::kElbowLeft, Part::kElbowRight));
        const Blob* fore = blob(pick(Part::kForearmLeft, Part::kForearmRight));
        const Blob* thigh = blob(pick(Part::kThighLeft, Part::kThighRight));
        const Blob* kb = blob(pick(Part::kKneeLeft, Part::kKneeRight));
        const Blob* shin = blob(pick(Part::kShinLeft, Part::kShinRight));
        // Shoulder: the upper end of the upper arm (its points near the one farthest from the
        // elbow side) where the arm is seen; else the seed's rule, the chest blob's highest point
        // and its sub-blob within shoulder_radius_m.
        if (upper && (eb || fore)) {
            set(shoulder, end_of(upper, (eb ? eb : fore)->centroid), upper->confidence, false);
        } else if (const Blob* chest = blob(pick(Part::kChestLeft, Part::kChestRight))) {
            int hi = chest->points.front();
            for (int i : chest->points)
                if (pts[static_cast<std::size_t>(i)].z() > pts[static_cast<std::size_t>(hi)].z()) hi = i;
            std::vector<int> sub;
            for (int i : chest->points)
                if ((pts[static_cast<std::size_t>(i)] - pts[static_cast<std::size_t>(hi)]).norm() < c.shoulder_radius_m) sub.push_back(i);
            set(shoulder, sub, chest->confidence, false);
        }
        // Elbow: its blob, else the upper-arm point farthest from the shoulder.
        if (eb) {
            set(elbow, eb->points, eb->confidence, false);
        } else if (upper && sk[shoulder].valid) {
            set(elbow, farthest(upper, sk[shoulder].position), upper->confidence, true);
        }
        if (const Blob* hd = blob(pick(Part::kHandLeft, Part::kHandRight))) {
            set(wrist, hd->points, hd->confidence, false);
        } else if (fore && sk[elbow].valid) {
            set(wrist, farthest(fore, sk[elbow].position), fore->confidence, true);
        }
        // Hip: the upper end of the thigh where the leg is seen; else the seed's rule, the lowest
        // part of the hip blob (the blob holds much of the lower torso).
        if (thigh && (kb || shin)) {
            set(hip, end_of(thigh, (kb ? kb : shin)->centroid), thigh->confidence, false);
        } else if (const Blob* hb = blob(pick(Part::kHipLeft, Part::kHipRight))) {
            double lo = 1e9, hi = -1e9;
            for (int i : hb->points) lo = std::min(lo, pts[static_cast<std::size_t>(i)].z()), hi = std::max(hi, pts[static_cast<std::size_t>(i)].z());
            std::vector<int> sub;
            for (int i : hb->points)
                if (pts[static_cast<std::size_t>(i)].z() <= lo + c.hip_lower_fraction * (hi - lo)) sub.push_back(i);
            set(hip, sub, hb->confidence, false);
        }
        if (kb) {
            set(knee, kb->points, kb->confidence, false);
        } else if (thigh && sk[hip].valid) {
            set(knee, farthest(thigh, sk[hip].position), thigh->confidence, true);
        }
        // Ankle: the lower end of the shin; else the foot blob.
        if (shin && sk[knee].valid) {
            set(ankle, end_of(shin, sk[knee].position), shin->confidence, false);
        } else if (const Blob* fb = blob(pick(Part::kFootLeft, Part::kFootRight))) {
            set(ankle, fb->points, fb->confidence, true);
        }
    }
    // Head: ears from the halves, the nose from the pixels nearest the camera.
    const Blob* hl = blob(Part::kHeadLeft);
    const Blob* hr = blob(Part::kHeadRight);
    if (hl) set(Joint::kLeftEar, hl->points, hl->confidence, false);
    if (hr) set(Joint::kRightEar, hr->points, hr->confidence, false);
    if (hl || hr) {
        std::vector<int> head;
        if (hl) head.insert(head.end(), hl->points.begin(), hl->points.end());
        if (hr) head.insert(head.end(), hr->points.begin(), hr->points.end());
        float nearest = std::numeric_limits<float>::max();
        for (int i : head) nearest = std::min(nearest, cam_z[static_cast<std::size_t>(i)]);
        std::vector<int> front;
        for (int i : head)
            if (cam_z[static_cast<std::size_t>(i)] < nearest + c.nose_depth_m) front.push_back(i);
        set(Joint::kNose, front, (hl ? hl->confidence : 0) * 0.5 + (hr ? hr->confidence : 0) * 0.5, false);
    }
    sk.DeriveChest();
    int n = 0;
    double conf = 0;
    for (const auto& j : sk.joints)
        if (j.valid) conf += j.confidence, ++n;
    sk.score = n ? static_cast<float>(conf / n) : 0.0f;
    if (stats) *stats = st;
    return sk;
}

}  // namespace percept::fusion
