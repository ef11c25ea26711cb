#include "percept/calib/PeopleRefinement.hpp"

#include "percept/calib/Floor.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace percept::calib {
namespace {

struct Sample {
    double t;
    Eigen::Vector2d xy;
    Eigen::Vector2d away;  // horizontal unit vector from the camera towards the person
};

// A planar rigid correction in the world: x' = R(yaw) x + t.
struct Planar {
    double yaw = 0;
    Eigen::Vector2d t = Eigen::Vector2d::Zero();
    Eigen::Vector2d Apply(const Eigen::Vector2d& p) const { return Eigen::Rotation2Dd(yaw) * p + t; }
    Planar Then(const Planar& next) const {  // next after this
        return {yaw + next.yaw, Eigen::Rotation2Dd(next.yaw) * t + next.t};
    }
    Isometry3d ToIsometry() const {
        Isometry3d T = Isometry3d::Identity();
        T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        T.translation() = Eigen::Vector3d(t.x(), t.y(), 0);
        return T;
    }
};

// The track's position at t (the visible-surface offset added), by linear interpolation.
std::optional<Eigen::Vector2d> Interpolate(const std::vector<Sample>& track, double t, double max_gap, double offset) {
    const auto it = std::lower_bound(track.begin(), track.end(), t, [](const Sample& s, double v) { return s.t < v; });
    if (it != track.end() && std::abs(it->t - t) < 1e-9) return it->xy + offset * it->away;
    if (it == track.begin() || it == track.end()) return std::nullopt;
    const Sample& b = *it;
    const Sample& a = *(it - 1);
    if (b.t - a.t > max_gap) return std::nullopt;
    const double s = (t - a.t) / (b.t - a.t);
    return a.xy + offset * a.away + s * (b.xy + offset * b.away - a.xy - offset * a.away);
}

// The 2-D rigid motion that best maps a onto b (least squares).
Planar Procrustes(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
    Eigen::Vector2d ma = Eigen::Vector2d::Zero(), mb = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < a.size(); ++i) {
        ma += a[i];
        mb += b[i];
    }
    ma /= static_cast<double>(a.size());
    mb /= static_cast<double>(b.size());
    double sin_sum = 0, cos_sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Eigen::Vector2d p = a[i] - ma, q = b[i] - mb;
        cos_sum += p.dot(q);
        sin_sum += p.x() * q.y() - p.y() * q.x();
    }
    Planar out;
    out.yaw = std::atan2(sin_sum, cos_sum);
    out.t = mb - Eigen::Rotation2Dd(out.yaw) * ma;
    return out;
}

}  // namespace

RefinementResult RefineFromPeople(const NetworkInfo& network, const std::vector<PersonSighting>& sightings,
                                  const std::map<std::string, detect::Plane>& floors, const RefinementOptions& options) {
    RefinementResult result;
    result.network = network;
    std::vector<CameraInfo*> cams;
    for (auto& c : result.network.cameras) {
        if (c.mount == Mount::kFixed) cams.push_back(&c);
    }
    PERCEPT_ENSURE(cams.size() >= 2, "refinement needs two or more fixed cameras, the network has {}", cams.size());
    std::size_t ref = 0;
    if (!options.reference.empty()) {
        const auto it = std::find_if(cams.begin(), cams.end(), [&](const CameraInfo* c) { return c->id == options.reference; });
        PERCEPT_ENSURE(it != cams.end(), "the reference camera '{}' is not a fixed camera of the network", options.reference);
        ref = static_cast<std::size_t>(it - cams.begin());
    }

    // 1. The floor of each camera: tilt and height.
    for (CameraInfo* c : cams) {
        CameraRefinement r;
        r.id = c->id;
        const auto it = floors.find(c->id);
        if (it != floors.end()) {
            const FloorResidual residual = FloorResidualOf(c->T_world_cam, it->second);
            r.floor_tilt_deg = residual.tilt_deg;
            r.floor_height_mm = residual.height_mm;
            if (r.floor_tilt_deg <= options.max_tilt_deg && std::abs(r.floor_height_mm) <= options.max_height_m * 1000) {
                c->T_world_cam = LevelOnFloor(c->T_world_cam, it->second);
                r.floor_applied = true;
            }
        }
        result.cameras.push_back(r);
    }

    // 2. The person's track per camera, in the world (x, y), by time.
    std::vector<std::vector<Sample>> tracks(cams.size());
    const Stamp t0 = sightings.empty() ? 0 : std::min_element(sightings.begin(), sightings.end(), [](const auto& a, const auto& b) {
                                                 return a.stamp_ns < b.stamp_ns;
                                             })->stamp_ns;
    for (const auto& s : sightings) {
        for (std::size_t i = 0; i < cams.size(); ++i) {
            if (cams[i]->id != s.camera_id) continue;
            const Eigen::Vector3d w = cams[i]->T_world_cam * s.point_cam;
            Eigen::Vector2d away = w.head<2>() - cams[i]->T_world_cam.translation().head<2>();
            if (away.norm() < 1e-6) continue;
            tracks[i].push_back({static_cast<double>(s.stamp_ns - t0) * 1e-9, w.head<2>(), away.normalized()});
        }
    }
    int with_track = 0;
    for (auto& t : tracks) {
        std::sort(t.begin(), t.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
        with_track += t.empty() ? 0 : 1;
    }
    PERCEPT_ENSURE(with_track >= 2, "the person was seen by {} camera(s); refinement needs two or more", with_track);

    std::vector<Planar> correction(cams.size());
    // A camera sees the near side of the person: its points lie `offset` short of the person's
    // axis along the line of sight (given, or estimated with the corrections).
    double offset = options.near_side_m;
    // The matches of camera i against the mean of the others (with their corrections), and the
    // line-of-sight direction of each match.
    std::vector<Eigen::Vector2d> dirs;
    auto matches = [&](std::size_t i, std::vector<Eigen::Vector2d>& a, std::vector<Eigen::Vector2d>& b) {
        a.clear();
        b.clear();
        dirs.clear();
        for (const Sample& s : tracks[i]) {
            Eigen::Vector2d sum = Eigen::Vector2d::Zero();
            int n = 0;
            for (std::size_t o = 0; o < cams.size(); ++o) {
                if (o == i) continue;
                if (const auto p = Interpolate(tracks[o], s.t, options.max_gap_s, offset)) {
                    sum += correction[o].Apply(*p);
                    ++n;
                }
            }
            if (n == 0) continue;
            a.push_back(correction[i].Apply(s.xy + offset * s.away));
            b.push_back(sum / n);
            dirs.push_back(Eigen::Rotation2Dd(correction[i].yaw) * s.away);
        }
    };
    auto rms = [](const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
        double sum = 0;
        for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k] - b[k]).squaredNorm();
        return a.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(a.size())) * 1000;
    };
    std::vector<Eigen::Vector2d> a, b;
    for (std::size_t i = 0; i < cams.size(); ++i) {
        matches(i, a, b);
        result.cameras[i].matches = static_cast<int>(a.size());
        result.cameras[i].before_mm = rms(a, b);
    }
    for (int round = 0; round < options.rounds; ++round) {
        for (std::size_t i = 0; i < cams.size(); ++i) {
            if (i == ref || result.cameras[i].matches < options.min_matches) continue;
            matches(i, a, b);
            // Trim the worst matches (another cluster taken for the person, a track that jumps).
            std::vector<double> d;
            for (std::size_t k = 0; k < a.size(); ++k) d.push_back((a[k] - b[k]).norm());
            std::vector<double> sorted = d;
            std::sort(sorted.begin(), sorted.end());
            const double limit = std::max(0.05, 3.0 * sorted[sorted.size() / 2]);
            std::vector<Eigen::Vector2d> ka, kb;
            for (std::size_t k = 0; k < a.size(); ++k) {
                if (d[k] <= limit) {
                    ka.push_back(a[k]);
                    kb.push_back(b[k]);
                }
            }
            if (static_cast<int>(ka.size()) < options.min_matches) continue;
            correction[i] = correction[i].Then(Procrustes(ka, kb));
        }
        if (options.estimate_offset) {
            // The offset's step: the mean disagreement along the lines of sight, over every
            // camera (the others' offsets enter the targets, hence the damping).
            double along = 0;
            std::size_t count = 0;
            for (std::size_t i = 0; i < cams.size(); ++i) {
                matches(i, a, b);
                for (std::size_t k = 0; k < a.size(); ++k) {
                    along += (b[k] - a[k]).dot(dirs[k]);
                    ++count;
                }
            }
            if (count > 0) offset = std::clamp(offset + 0.7 * along / static_cast<double>(count), 0.0, 0.3);
        }
    }
    result.offset_m = offset;

    // 3. Keep a camera's correction only when it is plausible and improves its agreement.
    for (std::size_t i = 0; i < cams.size(); ++i) {
        auto& r = result.cameras[i];
        r.dx_mm = correction[i].t.x() * 1000;
        r.dy_mm = correction[i].t.y() * 1000;
        r.dyaw_deg = correction[i].yaw * 180 / M_PI;
        if (i == ref) {
            r.why_not = "the reference";
            continue;
        }
        matches(i, a, b);
        r.after_mm = rms(a, b);
        if (r.matches < options.min_matches) {
            r.why_not = fmt::format("{} matched instants (fewer than {})", r.matches, options.min_matches);
        } else if (correction[i].t.norm() > options.max_shift_m || std::abs(r.dyaw_deg) > options.max_yaw_deg) {
            r.why_not = fmt::format("the correction ({:.0f} mm, {:.1f} deg) is larger than a calibration error could be",
                                    correction[i].t.norm() * 1000, r.dyaw_deg);
        } else if (r.after_mm >= options.improvement * r.before_mm) {
            r.why_not = fmt::format("no improvement ({:.0f} -> {:.0f} mm)", r.before_mm, r.after_mm);
        } else {
            r.applied = true;
        }
        if (!r.applied) correction[i] = Planar{};
    }
    double before = 0, after = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < cams.size(); ++i) {
        matches(i, a, b);
        auto& r = result.cameras[i];
        r.after_mm = rms(a, b);
        before += r.before_mm * r.before_mm * r.matches;
        after += r.after_mm * r.after_mm * static_cast<double>(a.size());
        n += a.size();
        if (r.applied) cams[i]->T_world_cam = correction[i].ToIsometry() * cams[i]->T_world_cam;
    }
    result.before_mm = n ? std::sqrt(before / static_cast<double>(n)) : 0;
    result.after_mm = n ? std::sqrt(after / static_cast<double>(n)) : 0;
    return result;
}

}  // namespace percept::calib
