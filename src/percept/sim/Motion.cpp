#include "percept/sim/Motion.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>
#include <cmath>

namespace percept::sim {

namespace {

using Eigen::AngleAxisd;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

double Smooth(double s) {
    s = std::clamp(s, 0.0, 1.0);
    return s * s * (3 - 2 * s);
}

Eigen::Isometry3d Pelvis(const Vector2d& p, double heading, const Eigen::Matrix3d& extra,
                         double z = 0.9) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = AngleAxisd(heading, Vector3d::UnitZ()).toRotationMatrix() * extra;
    T.translation() = Vector3d(p.x(), p.y(), z);
    return T;
}

// Position and heading along a polyline at arc position given by time.
void AlongPath(const std::vector<Vector2d>& path, const std::vector<double>& cum_time, double t,
               Vector2d& pos, double& heading, double& distance) {
    std::size_t i = 0;
    while (i + 2 < path.size() && t > cum_time[i + 1]) ++i;
    const double dt = cum_time[i + 1] - cum_time[i];
    const double s = dt > 0 ? std::clamp((t - cum_time[i]) / dt, 0.0, 1.0) : 1.0;
    pos = path[i] + s * (path[i + 1] - path[i]);
    distance = 0;
    for (std::size_t k = 0; k < i; ++k) distance += (path[k + 1] - path[k]).norm();
    distance += s * (path[i + 1] - path[i]).norm();
    // Heading turns smoothly near a corner: blend the two segment directions over the last and
    // first 0.4 s of each segment.
    auto dir = [&](std::size_t k) {
        const Vector2d v = path[k + 1] - path[k];
        return std::atan2(v.y(), v.x());
    };
    heading = dir(i);
    const double blend = 0.4;
    if (i + 2 < path.size() && cum_time[i + 1] - t < blend) {
        double next = dir(i + 1), d = std::remainder(next - heading, 2 * kPi);
        heading += 0.5 * Smooth(1 - (cum_time[i + 1] - t) / blend) * d;
    } else if (i > 0 && t - cum_time[i] < blend) {
        double prev = dir(i - 1), d = std::remainder(prev - heading, 2 * kPi);
        heading += 0.5 * (1 - Smooth((t - cum_time[i]) / blend)) * d;
    }
}

}  // namespace

bool ParseLyingPose(const std::string& name, LyingPose& out) {
    for (LyingPose p : {LyingPose::kBack, LyingPose::kFront, LyingPose::kSide, LyingPose::kCurled,
                        LyingPose::kSpread}) {
        if (name == LyingPoseName(p)) {
            out = p;
            return true;
        }
    }
    return false;
}

std::string_view LyingPoseName(LyingPose pose) {
    switch (pose) {
        case LyingPose::kBack: return "back";
        case LyingPose::kFront: return "front";
        case LyingPose::kSide: return "side";
        case LyingPose::kCurled: return "curled";
        case LyingPose::kSpread: return "spread";
    }
    return "back";
}

BodyPose StandingPose(const Vector2d& position, double heading) {
    BodyPose p;
    p.T_world_pelvis = Pelvis(position, heading, Eigen::Matrix3d::Identity());
    for (LimbAngles* l : {&p.left, &p.right}) {
        l->shoulder_abd = 0.10;
        l->elbow_flex = 0.15;
        l->knee_flex = 0.03;
    }
    return p;
}

BodyPose LyingBodyPose(const Vector2d& position, double heading, LyingPose kind) {
    BodyPose p = StandingPose(position, heading);
    const Eigen::Matrix3d on_back = AngleAxisd(-kPi / 2, Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d on_front = AngleAxisd(kPi / 2, Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d on_side =
        on_back * AngleAxisd(kPi / 2, Vector3d::UnitZ()).toRotationMatrix();
    switch (kind) {
        case LyingPose::kBack:
            p.T_world_pelvis = Pelvis(position, heading, on_back, 0.2);
            p.left.shoulder_abd = p.right.shoulder_abd = 0.3;
            break;
        case LyingPose::kFront:
            p.T_world_pelvis = Pelvis(position, heading, on_front, 0.2);
            p.left.shoulder_flex = p.right.shoulder_flex = 2.6;  // arms above the head
            p.left.shoulder_abd = p.right.shoulder_abd = 0.4;
            p.left.elbow_flex = p.right.elbow_flex = 0.6;
            p.head_yaw = 0.9;
            break;
        case LyingPose::kSide:
            p.T_world_pelvis = Pelvis(position, heading, on_side, 0.2);
            p.left.hip_flex = 0.35;
            p.left.knee_flex = 0.6;
            p.right.shoulder_flex = 0.8;
            break;
        case LyingPose::kCurled:
            p.T_world_pelvis = Pelvis(position, heading, on_side, 0.2);
            for (LimbAngles* l : {&p.left, &p.right}) {
                l->hip_flex = 1.4;
                l->knee_flex = 1.7;
                l->shoulder_flex = 1.2;
                l->elbow_flex = 1.6;
            }
            p.spine_pitch = 0.5;
            p.head_pitch = 0.4;
            break;
        case LyingPose::kSpread:
            p.T_world_pelvis = Pelvis(position, heading, on_back, 0.2);
            p.left.shoulder_abd = p.right.shoulder_abd = 1.4;
            p.left.hip_abd = p.right.hip_abd = 0.45;
            break;
    }
    return p;
}

namespace {
// Where a fall comes to rest: the body about 0.6 m from the feet, forward or backward.
Vector2d FallRest(const Vector2d& feet, double heading, LyingPose lying) {
    return feet + (lying == LyingPose::kFront ? 0.6 : -0.6) * Vector2d(std::cos(heading), std::sin(heading));
}
}  // namespace

Motion::Motion(Script script) {
    std::vector<Action> actions = std::move(script.actions);
    script.actions.clear();
    script_ = std::move(script);
    pos_ = script_.start;
    heading_ = script_.heading_rad;
    for (const Action& a : actions) Append(a);
}

void Motion::Append(const Action& a) {
    const std::size_t i = script_.actions.size();  // for the messages: action i + 1
    Segment seg;
    seg.action = a;
    seg.t0 = t_;
    seg.from = pos_;
    seg.heading = heading_;
    seg.lying_before = lying_;
    seg.down_before = down_;
    switch (a.kind) {
        case Action::Kind::kWalk: {
            PERCEPT_ENSURE(!a.waypoints.empty(), "action {}: a walk needs waypoints", i + 1);
            PERCEPT_ENSURE(!down_, "action {}: a person lying after a fall cannot walk", i + 1);
            seg.path.push_back(pos_);
            for (const Vector2d& w : a.waypoints) {
                if ((w - seg.path.back()).norm() > 1e-6) seg.path.push_back(w);
            }
            if (seg.path.size() == 1) seg.path.push_back(pos_ + Vector2d(1e-3, 0));
            PERCEPT_ENSURE(a.speeds_mps.size() == 1 || a.speeds_mps.size() == seg.path.size() - 1,
                           "action {}: give one speed, or one per path segment ({})", i + 1,
                           seg.path.size() - 1);
            seg.cum_time.push_back(t_);
            for (std::size_t k = 0; k + 1 < seg.path.size(); ++k) {
                const double v = a.speeds_mps.size() == 1 ? a.speeds_mps[0] : a.speeds_mps[k];
                PERCEPT_ENSURE(v > 0.05 && v < 3.0,
                               "action {}: walking speed {} m/s is outside (0.05, 3)", i + 1, v);
                seg.cum_time.push_back(seg.cum_time.back() +
                                       (seg.path[k + 1] - seg.path[k]).norm() / v);
            }
            t_ = seg.cum_time.back();
            pos_ = seg.path.back();
            const Vector2d last = seg.path.back() - seg.path[seg.path.size() - 2];
            heading_ = std::atan2(last.y(), last.x());
            break;
        }
        case Action::Kind::kFall:
            PERCEPT_ENSURE(!down_, "action {}: the person is already lying", i + 1);
            seg.lying = lying_ = a.lying;
            t_ += kFallDurationS;
            pos_ = FallRest(pos_, heading_, lying_);
            down_ = true;
            break;
        case Action::Kind::kLie:
            PERCEPT_ENSURE(down_, "action {}: 'lie' must follow a fall", i + 1);
            PERCEPT_ENSURE(a.duration_s > 0, "action {}: duration must be > 0", i + 1);
            seg.lying = lying_;
            t_ += a.duration_s;
            break;
        default:
            PERCEPT_ENSURE(a.duration_s > 0, "action {}: duration must be > 0, got {}", i + 1,
                           a.duration_s);
            PERCEPT_ENSURE(!down_, "action {}: a person lying after a fall stays down", i + 1);
            t_ += a.duration_s;
            break;
    }
    seg.t1 = t_;
    segments_.push_back(std::move(seg));
    script_.actions.push_back(a);
    end_time_ = t_;
}

void Motion::PopBack() {
    if (segments_.empty()) return;
    const Segment& s = segments_.back();
    t_ = s.t0;
    pos_ = s.from;
    heading_ = s.heading;
    lying_ = s.lying_before;
    down_ = s.down_before;
    segments_.pop_back();
    script_.actions.pop_back();
    end_time_ = t_;
}

const Motion::Segment& Motion::SegmentAt(double t) const {
    auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                               [](double x, const Segment& s) { return x < s.t1; });
    return it == segments_.end() ? segments_.back() : *it;
}

bool Motion::PositionAt(double t, Eigen::Vector2d& position) const {
    position = script_.start;
    if (segments_.empty()) return true;
    const Segment& s = SegmentAt(t);
    const double local = std::clamp(t, s.t0, s.t1) - s.t0;
    position = s.from;
    switch (s.action.kind) {
        case Action::Kind::kWalk: {
            double heading = s.heading, dist = 0;
            AlongPath(s.path, s.cum_time, s.t0 + local, position, heading, dist);
            return true;
        }
        case Action::Kind::kLeave: return false;
        case Action::Kind::kFall:
            position = s.from + Smooth(local / (s.t1 - s.t0)) * (FallRest(s.from, s.heading, s.lying) - s.from);
            return true;
        default: return true;
    }
}

PersonState Motion::At(double t) const {
    PersonState st;
    st.position = script_.start;
    st.heading_rad = script_.heading_rad;
    st.pose = StandingPose(st.position, st.heading_rad);
    if (segments_.empty()) return st;
    const Segment& s = SegmentAt(t);
    const double local = std::clamp(t, s.t0, s.t1) - s.t0;
    const double span = s.t1 - s.t0;
    st.activity = s.action.kind;
    st.position = s.from;
    st.heading_rad = s.heading;
    switch (s.action.kind) {
        case Action::Kind::kWalk: {
            double dist = 0;
            AlongPath(s.path, s.cum_time, s.t0 + local, st.position, st.heading_rad, dist);
            BodyPose p = StandingPose(st.position, st.heading_rad);
            const double stride = 1.45;  // metres per gait cycle
            const double phase = 2 * kPi * dist / stride;
            const double sw = std::sin(phase);
            // Ease in and out of the gait over the first and last 0.3 s.
            const double amp = Smooth(local / 0.3) * Smooth((span - local) / 0.3);
            p.left.hip_flex = amp * 0.42 * sw;
            p.right.hip_flex = -amp * 0.42 * sw;
            p.left.knee_flex = 0.05 + amp * 0.55 * std::max(0.0, std::sin(phase + 1.2));
            p.right.knee_flex = 0.05 + amp * 0.55 * std::max(0.0, std::sin(phase + 1.2 + kPi));
            p.left.shoulder_flex = -amp * 0.35 * sw;
            p.right.shoulder_flex = amp * 0.35 * sw;
            p.left.elbow_flex = p.right.elbow_flex = 0.25 + amp * 0.1;
            p.spine_yaw = -amp * 0.06 * sw;
            st.pose = p;
            break;
        }
        case Action::Kind::kStand:
        case Action::Kind::kLeave:
            st.pose = StandingPose(st.position, st.heading_rad);
            st.present = s.action.kind != Action::Kind::kLeave;
            break;
        case Action::Kind::kGesture: {
            BodyPose p = StandingPose(st.position, st.heading_rad);
            const double up = Smooth(local / 0.5) * Smooth((span - local) / 0.5);
            p.right.shoulder_abd = 0.1 + up * (1.9 + 0.35 * std::sin(2 * kPi * 1.2 * local));
            p.right.elbow_flex = 0.15 + up * (0.5 + 0.3 * std::sin(2 * kPi * 1.2 * local + 1));
            p.left.shoulder_flex = up * 0.6 * (0.5 + 0.5 * std::sin(2 * kPi * 0.4 * local));
            p.left.elbow_flex = 0.15 + up * 0.8;
            p.head_yaw = up * 0.25 * std::sin(2 * kPi * 0.3 * local);
            st.pose = p;
            break;
        }
        case Action::Kind::kSit:
        case Action::Kind::kBend: {
            BodyPose target = StandingPose(st.position, st.heading_rad);
            if (s.action.kind == Action::Kind::kSit) {
                for (LimbAngles* l : {&target.left, &target.right}) {
                    l->hip_flex = 1.5;
                    l->knee_flex = 1.5;
                    l->shoulder_flex = 0.5;
                    l->elbow_flex = 1.0;
                }
                target.spine_pitch = -0.1;
            } else {
                target.spine_pitch = 1.25;
                target.head_pitch = -0.3;
                target.left.shoulder_flex = target.right.shoulder_flex = 1.2;
                target.left.knee_flex = target.right.knee_flex = 0.2;
            }
            const double w = Smooth(local / 0.8) * Smooth((span - local) / 0.8);
            st.pose = BodyPose::Blend(StandingPose(st.position, st.heading_rad), target, w);
            break;
        }
        case Action::Kind::kFall: {
            const Vector2d rest = FallRest(s.from, s.heading, s.lying);
            const double w = Smooth(local / span);
            st.pose = BodyPose::Blend(StandingPose(s.from, s.heading),
                                      LyingBodyPose(rest, s.heading, s.lying), w);
            st.position = s.from + w * (rest - s.from);
            st.fallen = local / span >= 0.7;
            break;
        }
        case Action::Kind::kLie:
            st.pose = LyingBodyPose(s.from, s.heading, s.lying);
            st.fallen = true;
            break;
    }
    return st;
}

}  // namespace percept::sim
