#include "percept/fusion/FrontalView.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace percept::fusion {

std::string_view ToString(FacingCue cue) {
    switch (cue) {
        case FacingCue::kVelocity: return "velocity";
        case FacingCue::kFeet: return "feet";
        case FacingCue::kPrevious: return "previous";
        case FacingCue::kHint: return "hint";
        case FacingCue::kNone: return "none";
    }
    return "?";
}

std::optional<FrontalFrame> FrontalTransform(std::span<const Eigen::Vector3f> points, const FacingHints& hints,
                                             const VirtualViewConfig& config) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (const auto& p : points)
        if (p.allFinite()) {
            sum += p.cast<double>();
            ++n;
        }
    if (n < static_cast<std::size_t>(std::max(3, config.min_points))) return std::nullopt;
    const Eigen::Vector3d K = sum / static_cast<double>(n);  // Eq. 3.7
    // PCA of the floor projection O.
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    Eigen::Vector2d feet = Eigen::Vector2d::Zero(), shins = Eigen::Vector2d::Zero();
    int n_feet = 0, n_shins = 0;
    for (const auto& p : points) {
        if (!p.allFinite()) continue;
        const Eigen::Vector2d q = p.head<2>().cast<double>() - K.head<2>();
        cov += q * q.transpose();
        if (p.z() < 0.15f) {
            feet += q;
            ++n_feet;
        } else if (p.z() > 0.25f && p.z() < 0.55f) {
            shins += q;
            ++n_shins;
        }
    }
    cov /= static_cast<double>(n);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    FrontalFrame f;
    f.axis = eig.eigenvectors().col(1).normalized();  // the major axis v̂
    const double minor = std::sqrt(std::max(eig.eigenvalues()(0), 1e-12));
    f.major_sigma_m = std::sqrt(std::max(eig.eigenvalues()(1), 0.0));
    f.elongation = f.major_sigma_m / minor;
    const Eigen::Vector2d normal(-f.axis.y(), f.axis.x());
    // Which of ±normal the person faces.
    double side = 0;
    if (hints.velocity && hints.velocity->norm() >= hints.min_speed_mps) {
        side = normal.dot(*hints.velocity);
        f.cue = FacingCue::kVelocity;
    }
    if (side == 0 && hints.previous && hints.previous->norm() > 0) {
        side = normal.dot(*hints.previous);
        f.cue = FacingCue::kPrevious;
    }
    if (side == 0 && hints.use_feet && n_feet >= 10 && n_shins >= 10) {
        // The feet reach forward of the shins (toes), barely behind them (heels).
        const double d = normal.dot(feet / n_feet - shins / n_shins);
        if (std::abs(d) > 0.02) {
            side = d;
            f.cue = FacingCue::kFeet;
        }
    }
    if (side == 0 && hints.hint && hints.hint->norm() > 0) {
        side = normal.dot(*hints.hint);
        f.cue = FacingCue::kHint;
    }
    if (side == 0) f.cue = FacingCue::kNone;
    f.facing = side < 0 ? Eigen::Vector2d(-normal) : normal;
    // With hints.direction_from_cue, a velocity or a previous facing gives the direction itself,
    // not only the side: the footprint's axis is noise when it is round (a standing person,
    // elongation near 1) and swings with the arms when walking.
    if (hints.direction_from_cue) {
        if (f.cue == FacingCue::kVelocity) f.facing = hints.velocity->normalized();
        else if (f.cue == FacingCue::kPrevious) f.facing = hints.previous->normalized();
    }
    // Rotate about z so that the facing becomes −y: angle of facing is φ, target −π/2.
    const double phi = std::atan2(f.facing.y(), f.facing.x());
    f.theta = -M_PI / 2 - phi;
    Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
    R.linear() = Eigen::AngleAxisd(f.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(-K.x(), -K.y(), 0.0);  // Eq. 3.7's t
    f.T_frontal_world = R * T;  // Eq. 3.4: rotate about the centroid's vertical
    return f;
}

std::optional<Eigen::Vector2d> MotionCentre(std::span<const Eigen::Vector3f> points, const Isometry3d& T_world_points,
                                            double max_z_m, int min_points) {
    Eigen::Vector2d all = Eigen::Vector2d::Zero(), low = Eigen::Vector2d::Zero();
    std::size_t n_all = 0, n_low = 0;
    for (const auto& p : points) {
        if (!p.allFinite()) continue;
        const Eigen::Vector3d w = T_world_points * p.cast<double>();
        all += w.head<2>();
        ++n_all;
        if (w.z() <= max_z_m) low += w.head<2>(), ++n_low;
    }
    if (n_all == 0) return std::nullopt;
    if (n_low >= static_cast<std::size_t>(std::max(1, min_points))) return Eigen::Vector2d(low / static_cast<double>(n_low));
    return Eigen::Vector2d(all / static_cast<double>(n_all));
}

FacingHints AdvanceFacing(FacingMemory& m, const Eigen::Vector2d& xy, double t_s, const FacingMemoryConfig& c) {
    FacingHints h;
    if (!xy.allFinite()) return h;
    const double dt = t_s - m.t_s;
    if (!m.started || !(dt > 1e-6) || dt > c.max_gap_s) {  // (re)start the velocity's history
        if (!m.started || !(dt > -1e-6) || t_s - m.facing_t_s > c.keep_facing_s) m.facing.reset();
        m.velocity.reset();
        m.started = true;
        m.xy = xy;
        m.t_s = t_s;
        h.previous = m.facing;
        return h;
    }
    const Eigen::Vector2d v = (xy - m.xy) / dt;
    const double a = 1.0 - std::exp(-dt / std::max(c.tau_s, 1e-6));
    m.velocity = m.velocity ? Eigen::Vector2d(*m.velocity + a * (v - *m.velocity)) : v;
    m.xy = xy;
    m.t_s = t_s;
    if (m.facing && t_s - m.facing_t_s > c.keep_facing_s) m.facing.reset();
    h.velocity = m.velocity;
    h.previous = m.facing;
    return h;
}

void RememberFacing(FacingMemory& m, const FrontalFrame& f) {
    if (f.cue == FacingCue::kNone) return;
    m.facing = f.facing;
    m.facing_t_s = m.t_s;
}

bool SeenFromBehind(const Eigen::Vector2d& facing, const Eigen::Vector3d& position, const Eigen::Vector3d& camera) {
    return facing.dot((camera - position).head<2>()) < 0;
}

namespace {
template <typename T>
void Flip(Image<T>& im) {
    for (int y = 0; y < im.height(); ++y) std::reverse(im.Row(y), im.Row(y) + im.width() * im.channels());
}
}  // namespace

void FlipHorizontal(Image<float>& image) { Flip(image); }
void FlipHorizontal(LabelImage& image) { Flip(image); }

Isometry3d VirtualCameraPose(const VirtualViewConfig& c) {
    Isometry3d T = Isometry3d::Identity();
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d::UnitX();   // image right
    R.col(1) = -Eigen::Vector3d::UnitZ();  // image down
    R.col(2) = Eigen::Vector3d::UnitY();   // optical axis
    T.linear() = R;
    T.translation() = Eigen::Vector3d(0, -c.distance_m, c.height_m);
    return T;
}

void RenderDepth(std::span<const Eigen::Vector3f> points, std::span<const std::uint8_t> labels, const Intrinsics& K,
                 const Isometry3d& T_cam_points, const VirtualViewConfig& c, VirtualImage& out) {
    const int w = K.width(), h = K.height();
    const bool with_labels = !labels.empty() && labels.size() == points.size();
    out.depth.Resize(w, h);
    out.depth.Fill(c.far_m);
    out.labels.Resize(w, h);
    out.labels.Fill(0);
    out.x0 = w, out.y0 = h, out.x1 = -1, out.y1 = -1;
    out.points = out.filled = 0;
    const Eigen::Matrix3f R = T_cam_points.linear().cast<float>();
    const Eigen::Vector3f t = T_cam_points.translation().cast<float>();
    const float fx = static_cast<float>(K.fx()), fy = static_cast<float>(K.fy());
    const float cx = static_cast<float>(K.cx()), cy = static_cast<float>(K.cy());
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!points[i].allFinite()) continue;
        const Eigen::Vector3f p = R * points[i] + t;
        if (!(p.z() > 0.05f) || p.z() >= c.far_m) continue;
        const int u = static_cast<int>(std::lround(fx * p.x() / p.z() + cx));
        const int v = static_cast<int>(std::lround(fy * p.y() / p.z() + cy));
        if (u < 0 || v < 0 || u >= w || v >= h) continue;
        float& d = out.depth(u, v);
        if (p.z() < d) {  // z-buffer
            if (d >= c.far_m) ++out.points;
            d = p.z();
            if (with_labels) out.labels(u, v) = labels[i];
            out.x0 = std::min(out.x0, u), out.x1 = std::max(out.x1, u);
            out.y0 = std::min(out.y0, v), out.y1 = std::max(out.y1, v);
        }
    }
    if (out.empty() || c.hole_fill_px <= 0) return;
    // Eq. 3.10: a hole takes its nearest valid pixel within t, when valid pixels lie on both
    // sides of it (in a row or a column) so that the silhouette is not grown outwards.
    const int reach = c.hole_fill_px;
    const auto valid = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && out.depth(x, y) < c.far_m; };
    static thread_local std::vector<std::pair<int, int>> fills;
    fills.clear();
    for (int y = out.y0; y <= out.y1; ++y)
        for (int x = out.x0; x <= out.x1; ++x) {
            if (valid(x, y)) continue;
            bool l = false, r = false, u = false, d = false;
            for (int k = 1; k <= reach; ++k) {
                l = l || valid(x - k, y), r = r || valid(x + k, y);
                u = u || valid(x, y - k), d = d || valid(x, y + k);
            }
            if (!((l && r) || (u && d))) continue;
            int best = std::numeric_limits<int>::max(), bx = -1, by = -1;
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx) {
                    const int dd = dx * dx + dy * dy;
                    if (dd < best && dd <= reach * reach && valid(x + dx, y + dy)) best = dd, bx = x + dx, by = y + dy;
                }
            if (bx >= 0) fills.emplace_back(y * w + x, by * w + bx);
        }
    for (const auto& [to, from] : fills) {
        out.depth.data()[to] = out.depth.data()[from];
        out.labels.data()[to] = out.labels.data()[from];
    }
    out.filled = fills.size();
}

}  // namespace percept::fusion
