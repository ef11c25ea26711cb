#include "percept/track/SkeletonTracker.hpp"

#include "percept/track/Hungarian.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace percept::track {


std::optional<Eigen::Vector3d> Centroid(const Skeleton3D& s) {
    if (s[Joint::kChest].valid && s[Joint::kChest].position.allFinite()) return s[Joint::kChest].position;
    if (auto torso = s.MeanPosition({Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftHip, Joint::kRightHip})) {
        return torso;
    }
    return s.MeanPosition();
}

SkeletonTracker::SkeletonTracker(const SkeletonTrackerConfig& config) : config_(config) {}

UkfConfig SkeletonTracker::JointFilterConfig(int joint) const {
    UkfConfig c = config_.joint_filter;
    const Joint j = static_cast<Joint>(joint);
    if (j == Joint::kLeftWrist || j == Joint::kRightWrist || j == Joint::kLeftAnkle || j == Joint::kRightAnkle)
        c.motion.accel_variance *= config_.extremity_accel_scale;
    return c;
}

Eigen::Matrix3d SkeletonTracker::JointCovariance(const Joint3D& j) const {
    const Eigen::Matrix3d& c = j.covariance;
    const bool usable = c.allFinite() && c.diagonal().minCoeff() > 1e-8;
    const double s = config_.default_joint_sigma_m, f = config_.min_measurement_sigma_m;
    return (usable ? c : Eigen::Matrix3d(s * s * Eigen::Matrix3d::Identity())) + f * f * Eigen::Matrix3d::Identity();
}

int SkeletonTracker::CameraIndex(const std::string& id) {
    const auto it = cameras_.find(id);
    if (it != cameras_.end()) return it->second;
    const int index = static_cast<int>(cameras_.size());
    cameras_.emplace(id, index);
    return index;
}

Eigen::Vector3d SkeletonTracker::Predicted(const JointState& js, Stamp t) const {
    // Constant velocity, but no further than the report horizon (a long extrapolation runs away).
    return js.filter->position() + js.filter->velocity() * std::min(ToSeconds(t - js.last_ns), config_.joint_report_timeout_s);
}

void SkeletonTracker::Measure(JointState& js, const Eigen::Vector3d& z, Stamp t, int camera) const {
    if (js.mafs.empty() && !config_.maf_windows.empty())
        for (std::size_t k : config_.maf_windows) js.mafs.emplace_back(k);
    for (auto& m : js.mafs) m.Update(z);
    if (config_.keep_alpha_beta) {
        // Algorithm 2 assumes one measurement per period: its velocity step beta r / dt blows
        // up the noise when asynchronous cameras deliver a joint a few milliseconds apart. The
        // measurements within alpha_beta_period_s are averaged into one step.
        if (!js.alpha_beta) {
            js.alpha_beta.emplace(z, config_.alpha, config_.beta);
            js.alpha_beta_ns = t;
        } else {
            js.alpha_beta_sum += z;
            ++js.alpha_beta_n;
            const double dt = ToSeconds(t - js.alpha_beta_ns);
            if (dt >= config_.alpha_beta_period_s) {
                js.alpha_beta->Update(js.alpha_beta_sum / js.alpha_beta_n, dt);
                js.alpha_beta_ns = t;
                js.alpha_beta_sum.setZero();
                js.alpha_beta_n = 0;
            }
        }
    }
    if (!config_.keep_view_samples) return;
    for (auto& v : js.views)
        if (v.camera == camera) {
            v.t = t;
            v.p = z;
            return;
        }
    js.views.push_back({camera, t, z});
}

void SkeletonTracker::Start(const Skeleton3D& s, const Eigen::Vector3d& centroid, Stamp t, int camera,
                            std::size_t views) {
    const double cs = config_.default_joint_sigma_m;
    TrackState track{next_id_++, KalmanFilter(centroid, cs * cs * Eigen::Matrix3d::Identity(), config_.centroid_motion),
                     {}, t, t, t, 1, false, centroid};
    for (int j = 0; j < kNumJoints; ++j) {
        if (!s.joints[j].valid) continue;
        track.joints[j].filter.emplace(s.joints[j].position, JointCovariance(s.joints[j]), JointFilterConfig(j));
        track.joints[j].last_ns = t;
        track.joints[j].measured_ns = t;
        Measure(track.joints[j], s.joints[j].position, t, camera);
    }
    // Several views agreeing on one skeleton is the evidence several frames give one view.
    if (config_.confirm_hits <= 1 || (config_.confirm_views > 0 && views >= static_cast<std::size_t>(config_.confirm_views)))
        Confirm(track, t);
    tracks_.push_back(std::move(track));
    ++stats_.tracks_created;
}

bool SkeletonTracker::UpdateFromViews(JointState& js, int joint, const std::vector<BearingView>& views,
                                      const std::vector<Isometry3d>& cams_from_world,
                                      const Eigen::Vector3d* triangulated, bool& all_rejected) {
    int applied = 0, rejected = 0;
    const double floor_m = config_.min_measurement_sigma_m;
    for (std::size_t k = 0; k < views.size(); ++k) {
        const BearingView& v = views[k];
        const Joint2D& q = v.skeleton.joints[static_cast<std::size_t>(joint)];
        if (!q.valid || !q.pixel.allFinite()) continue;
        const Isometry3d& T_cam_world = cams_from_world[k];
        if (triangulated) {  // a view the triangulation left out of this joint stays out
            const Eigen::Vector3d tc = T_cam_world * *triangulated;
            if (tc.z() < 0.1 || (v.intrinsics.Project(tc) - q.pixel).norm() > config_.bearing_max_error_px) continue;
        }
        const Eigen::Vector3d pc = T_cam_world * js.filter->position();
        if (pc.z() < 0.1) continue;
        // Pixel noise from the 2D estimator, plus the 3D model floor seen at this range.
        const double s_px = config_.bearing_pixel_sigma_px / std::max(0.05, static_cast<double>(q.score));
        const double f_px = 0.5 * (v.intrinsics.fx() + v.intrinsics.fy()) * floor_m / pc.z();
        const Eigen::Matrix2d R = (s_px * s_px + f_px * f_px) * Eigen::Matrix2d::Identity();
        auto h = [&](const Vector6d& x) -> Eigen::VectorXd {
            const Eigen::Vector3d p = T_cam_world * x.head<3>();
            if (p.z() < 0.05) return {};
            return v.intrinsics.Project(p);
        };
        const auto d2 = js.filter->UpdateNonlinear(h, q.pixel, R, config_.bearing_gate_chi2);
        if (!d2) continue;
        if (*d2 <= config_.bearing_gate_chi2) {
            ++applied;
            ++stats_.bearing_updates;
        } else {
            ++rejected;
            ++stats_.rejected_bearings;
        }
    }
    all_rejected = applied == 0 && rejected > 0;
    return applied > 0;
}

void SkeletonTracker::UpdateTrack(TrackState& track, const Skeleton3D& s, const Eigen::Vector3d& centroid, Stamp t,
                                  int camera, const std::vector<BearingView>* views) {
    const double cs = config_.default_joint_sigma_m;
    track.centroid.Update(centroid, cs * cs * Eigen::Matrix3d::Identity());
    track.last_seen = track.centroid.position();
    const bool bearing = config_.bearing_update && views && !views->empty();
    std::vector<Isometry3d> cams_from_world;  // each view's inverse pose, once for all joints
    if (bearing)
        for (const BearingView& v : *views) cams_from_world.push_back(v.T_world_cam.inverse());
    for (int j = 0; j < kNumJoints; ++j) {
        JointState& js = track.joints[j];
        const bool measured3d = s.joints[j].valid;
        if (!measured3d) {
            // A joint the instant did not triangulate (one view sees it) takes that view's bearing
            // only shortly after its last triangulation: along the ray nothing else holds it
            // (unbounded, such updates let joints drift metres on the simulator's 2 cameras).
            // It does not count as measured: its report still times out from the triangulation.
            if (!bearing || !js.filter || ToSeconds(t - js.measured_ns) > config_.bearing_single_view_s) continue;
            try {
                js.filter->Predict(ToSeconds(t - js.last_ns));
                js.last_ns = t;
                bool all_rejected = false;
                UpdateFromViews(js, j, *views, cams_from_world, nullptr, all_rejected);
            } catch (const Error&) {
                js.filter.reset();  // broke down: the next triangulation restarts it
                ++stats_.failed_joint_filters;
            }
            continue;
        }
        const Eigen::Matrix3d R = JointCovariance(s.joints[j]);
        const Eigen::Vector3d& z = s.joints[j].position;
        auto restart = [&] {
            js.filter.emplace(z, R, JointFilterConfig(j));
            js.mafs.clear();
            js.views.clear();
            js.alpha_beta.reset();
            js.alpha_beta_sum.setZero();
            js.alpha_beta_n = 0;
        };
        if (!js.filter) {
            js.filter.emplace(z, R, JointFilterConfig(j));
        } else {
            try {
                js.filter->Predict(ToSeconds(t - js.last_ns));
                js.last_ns = t;  // filter time; measured_ns stays until a measurement is taken
                // The joint gate on the triangulated joint either way (one outlier logic: a
                // bearing gate alone took views one by one and let fast wrists lag).
                if (js.filter->Mahalanobis2(z, R) > config_.joint_gate_chi2) {
                    ++stats_.rejected_joints;
                    if (++js.rejected < config_.reinit_after_rejections) continue;
                    restart();  // the filter lost the joint
                    ++stats_.reinitialized_joints;
                } else if (bearing) {
                    bool all_rejected = false;
                    if (!UpdateFromViews(js, j, *views, cams_from_world, &z, all_rejected)) js.filter->Update(z, R);
                } else {
                    js.filter->Update(z, R);
                }
            } catch (const Error&) {
                // A covariance that lost positive definiteness (or went non-finite) even after
                // jitter: the filter restarts from this measurement, counted apart.
                restart();
                ++stats_.failed_joint_filters;
            }
        }
        js.rejected = 0;
        js.last_ns = t;
        js.measured_ns = t;
        Measure(js, z, t, camera);
    }
    track.last_ns = t;
    track.filter_ns = t;
    ++track.hits;
    if (!track.confirmed && track.hits >= config_.confirm_hits) Confirm(track, t);
}

void SkeletonTracker::Confirm(TrackState& track, Stamp t) {
    track.confirmed = true;
    auto best = lost_.end();
    double best_d = config_.reacquire_distance_m;
    for (auto it = lost_.begin(); it != lost_.end(); ++it) {
        if (ToSeconds(t - it->lost_ns) > config_.reacquire_timeout_s) continue;
        const double d = (it->position - track.centroid.position()).head<2>().norm();
        if (d <= best_d) best_d = d, best = it;
    }
    if (best == lost_.end()) return;
    track.id = best->id;
    lost_.erase(best);
    ++stats_.tracks_reacquired;
}

void SkeletonTracker::Process(const NodeOutput& out, const std::vector<std::vector<BearingView>>* views) {
    PERCEPT_ENSURE(!views || views->size() == out.skeletons.size(), "{} view lists for {} skeletons",
                   views ? views->size() : 0, out.skeletons.size());
    ++stats_.inputs;
    const Stamp t = out.stamp_ns;
    if (any_ && t < newest_ns_) {
        ++stats_.late_inputs;
        return;
    }
    any_ = true;
    newest_ns_ = t;
    const int camera = CameraIndex(out.camera_id);
    const WorldSkeletons in = ToWorld(out, views);

    // Tracks unseen for longer than their timeout end before this input is associated: after a
    // gap in the inputs (a camera that sent nothing), a stale track's grown covariance would
    // otherwise take whoever appears, anywhere near.
    RemoveTimedOut(t);
    // Predict every track's centroid to this instant.
    for (TrackState& track : tracks_) {
        track.centroid.Predict(ToSeconds(t - track.filter_ns));
        track.filter_ns = t;
    }
    std::vector<Eigen::Vector3d> chests;
    const Eigen::MatrixXd cost = AssociationCosts(in, t, chests);
    std::vector<bool> matched(in.skeletons.size(), false);
    for (const auto& [i, k] : AssignWithGate(cost, config_.gate_chi2)) {
        UpdateTrack(tracks_[k], in.skeletons[i], chests[i * tracks_.size() + k], t, camera, in.views[i]);
        matched[i] = true;
    }
    MergeDuplicates(t);
    StartUnmatched(in, matched, t, camera);
}

SkeletonTracker::WorldSkeletons SkeletonTracker::ToWorld(const NodeOutput& out,
                                                         const std::vector<std::vector<BearingView>>* views) {
    WorldSkeletons in;
    for (std::size_t input = 0; input < out.skeletons.size(); ++input) {
        ++stats_.skeletons;
        Skeleton3D w = out.skeletons[input].Transformed(out.T_world_cam);
        // Positions only: a joint without a usable covariance gets default_joint_sigma_m.
        stats_.invalid_joints += static_cast<std::size_t>(w.DropNonFiniteJoints(false));
        const auto c = Centroid(w);
        if (!c) {
            ++stats_.empty_skeletons;
            continue;
        }
        in.skeletons.push_back(std::move(w));
        in.centroids.push_back(*c);
        in.views.push_back(views ? &(*views)[input] : nullptr);
    }
    return in;
}

// Costs: squared Mahalanobis distance between a skeleton and each track over the joints both
// have (the per-axis median of measured − predicted over those joints: a camera that sees only
// the legs compares legs with legs), under the track's centroid covariance. The track's chest
// estimate is that residual added to the track's chest.
Eigen::MatrixXd SkeletonTracker::AssociationCosts(const WorldSkeletons& in, Stamp t,
                                                  std::vector<Eigen::Vector3d>& chests) const {
    const double as = config_.association_sigma_m;
    const Eigen::Matrix3d R = as * as * Eigen::Matrix3d::Identity();
    const double inf = std::numeric_limits<double>::infinity();
    const auto& skeletons = in.skeletons;
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(skeletons.size()), static_cast<Eigen::Index>(tracks_.size()));
    const std::size_t n_tracks = tracks_.size();
    chests.assign(skeletons.size() * n_tracks, Eigen::Vector3d::Zero());
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
        const TrackState& tr = tracks_[k];
        const Eigen::Vector3d chest = tr.centroid.position();
        const Eigen::Matrix3d S_inv = (tr.centroid.covariance().topLeftCorner<3, 3>() + R).inverse();
        std::array<Eigen::Vector3d, kNumJoints> predicted;
        for (int j = 0; j < kNumJoints; ++j) {
            const JointState& js = tr.joints[j];
            if (js.filter) predicted[j] = Predicted(js, t);
        }
        // A cheap bound first: a skeleton whose centroid is horizontally farther from the track
        // than pre_gate can not pass the gate (the costly robust residual is skipped, so the
        // cost of a set grows with the people near each skeleton, not with all tracks).
        const double horizontal_var = std::max(tr.centroid.covariance()(0, 0), tr.centroid.covariance()(1, 1));
        const double pre_gate = config_.pre_gate_m + std::sqrt(config_.gate_chi2 * (horizontal_var + as * as));
        for (std::size_t i = 0; i < skeletons.size(); ++i) {
            const auto row = static_cast<Eigen::Index>(i), col = static_cast<Eigen::Index>(k);
            if ((in.centroids[i] - chest).head<2>().squaredNorm() > pre_gate * pre_gate) {
                cost(row, col) = inf;
                continue;
            }
            // The residual between skeleton and track: the per-axis median over the joints
            // both have of (measured − predicted), so one wrong joint cannot pull it away.
            std::array<double, kNumJoints> rx{}, ry{}, rz{};
            int n = 0;
            for (int j = 0; j < kNumJoints; ++j) {
                if (!skeletons[i].joints[j].valid || !tr.joints[j].filter) continue;
                const Eigen::Vector3d d = skeletons[i].joints[j].position - predicted[j];
                rx[n] = d.x(), ry[n] = d.y(), rz[n] = d.z();
                ++n;
            }
            if (n == 0) {  // nothing in common: cannot be compared
                cost(row, col) = inf;
                continue;
            }
            auto median = [n](std::array<double, kNumJoints>& v) {
                std::sort(v.begin(), v.begin() + n);
                return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
            };
            const Eigen::Vector3d r(median(rx), median(ry), median(rz));
            cost(row, col) = r.dot(S_inv * r);
            // The centroid measurement must be absolute (the centroid filter chased its own
            // prediction when it was measured as "prediction + residual"): the skeleton's chest
            // when it has one, else the track's chest joint moved by the residual.
            const Joint3D& sc = skeletons[i][Joint::kChest];
            const bool track_chest = tr.joints[Index(Joint::kChest)].filter.has_value();
            chests[i * n_tracks + k] = sc.valid ? sc.position : (track_chest ? predicted[Index(Joint::kChest)] : chest) + r;
        }
    }
    return cost;
}

void SkeletonTracker::RemoveTimedOut(Stamp t) {
    // stable_partition, not remove_if: the timed-out tracks must stay intact to be remembered.
    const auto old = std::stable_partition(tracks_.begin(), tracks_.end(), [&](const TrackState& tr) {
        const double unseen = ToSeconds(t - tr.last_ns);
        return unseen <= (tr.confirmed ? config_.timeout_s : config_.tentative_timeout_s);
    });
    for (auto it = old; it != tracks_.end(); ++it) {
        if (it->confirmed && config_.reacquire_timeout_s > 0) lost_.push_back({it->id, it->last_seen, t});
    }
    stats_.tracks_removed += static_cast<std::size_t>(tracks_.end() - old);
    tracks_.erase(old, tracks_.end());
    lost_.erase(std::remove_if(lost_.begin(), lost_.end(),
                               [&](const LostTrack& l) { return ToSeconds(t - l.lost_ns) > config_.reacquire_timeout_s; }),
                lost_.end());
}

void SkeletonTracker::StartUnmatched(const WorldSkeletons& in, const std::vector<bool>& matched, Stamp t, int camera) {
    for (std::size_t i = 0; i < in.skeletons.size(); ++i) {
        if (matched[i]) continue;
        if (in.skeletons[i].CountValid() < config_.min_joints_to_start) {
            ++stats_.not_started;
            continue;
        }
        const bool crowded = std::any_of(tracks_.begin(), tracks_.end(), [&](const TrackState& tr) {
            return (tr.centroid.position() - in.centroids[i]).head<2>().norm() < config_.new_track_min_distance_m;
        });
        if (crowded) {
            ++stats_.not_started;
            continue;
        }
        Start(in.skeletons[i], in.centroids[i], t, camera, in.views[i] ? in.views[i]->size() : 1);
    }
}

void SkeletonTracker::MergeDuplicates(Stamp t) {
    if (config_.merge_distance_m <= 0) return;
    for (std::size_t a = 0; a < tracks_.size(); ++a) {
        for (std::size_t b = a + 1; b < tracks_.size(); ++b) {
            // Tracks whose centroids are well apart cannot be one person: skip the joint check.
            if ((tracks_[a].centroid.position() - tracks_[b].centroid.position()).head<2>().norm() >
                config_.pre_gate_m + config_.merge_distance_m)
                continue;
            std::array<double, kNumJoints> d{};
            int n = 0;
            const double horizon = config_.joint_report_timeout_s;
            for (int j = 0; j < kNumJoints; ++j) {
                const JointState& ja = tracks_[a].joints[j];
                const JointState& jb = tracks_[b].joints[j];
                if (!ja.filter || !jb.filter) continue;
                if (ToSeconds(t - ja.measured_ns) > horizon || ToSeconds(t - jb.measured_ns) > horizon)
                    continue;  // compare joints both measured lately
                d[static_cast<std::size_t>(n++)] = (Predicted(ja, t) - Predicted(jb, t)).norm();
            }
            if (n < 4) continue;
            if (UpperMedianInPlace(d.begin(), d.begin() + n) > config_.merge_distance_m) continue;
            // Keep the confirmed, else the older track (the identity the user has seen); it takes the
            // younger's joints it lacks.
            const bool a_first = tracks_[a].confirmed != tracks_[b].confirmed ? tracks_[a].confirmed
                                                                              : tracks_[a].first_ns <= tracks_[b].first_ns;
            const std::size_t keep = a_first ? a : b;
            const std::size_t drop = keep == a ? b : a;
            for (int j = 0; j < kNumJoints; ++j)
                if (!tracks_[keep].joints[j].filter && tracks_[drop].joints[j].filter)
                    tracks_[keep].joints[j] = tracks_[drop].joints[j];
            tracks_[keep].hits += tracks_[drop].hits;
            tracks_[keep].confirmed = tracks_[keep].confirmed || tracks_[drop].confirmed;
            tracks_[keep].last_ns = std::max(tracks_[keep].last_ns, tracks_[drop].last_ns);
            tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(drop));
            ++stats_.tracks_merged;
            ++stats_.tracks_removed;
            return MergeDuplicates(t);  // indices changed: start over (few tracks)
        }
    }
}

std::vector<Track> SkeletonTracker::Tracks(const TrackOutputOptions& options) const {
    std::size_t maf = 0;
    if (options.joints == JointOutput::kMovingAverage) {
        const auto it = std::find(config_.maf_windows.begin(), config_.maf_windows.end(), options.maf_window);
        PERCEPT_ENSURE(it != config_.maf_windows.end(), "MAF_{} is not kept by this tracker (maf_windows)",
                       options.maf_window);
        maf = static_cast<std::size_t>(it - config_.maf_windows.begin());
    }
    PERCEPT_ENSURE(options.joints != JointOutput::kViewAverage || config_.keep_view_samples,
                   "view averages are not kept by this tracker (keep_view_samples)");
    PERCEPT_ENSURE(options.joints != JointOutput::kAlphaBeta || config_.keep_alpha_beta,
                   "alpha-beta filters are not kept by this tracker (keep_alpha_beta)");
    const Stamp view_from = newest_ns_ - static_cast<Stamp>(options.view_window_s * 1e9);
    std::vector<Track> out;
    for (const TrackState& tr : tracks_) {
        if (!tr.confirmed) continue;
        Track t;
        t.id = tr.id;
        t.first_seen_ns = tr.first_ns;
        t.last_seen_ns = tr.last_ns;
        t.velocity = tr.centroid.velocity();
        Skeleton3D s;
        for (int j = 0; j < kNumJoints; ++j) {
            const JointState& js = tr.joints[j];
            if (!js.filter || ToSeconds(newest_ns_ - js.measured_ns) > config_.joint_report_timeout_s) continue;
            Joint3D& o = s.joints[j];
            if (options.joints == JointOutput::kUkf) {
                UnscentedKalmanFilter f = *js.filter;
                f.Predict(ToSeconds(newest_ns_ - js.last_ns));  // every joint at the same instant
                o.position = f.position();
                o.covariance = f.covariance().topLeftCorner<3, 3>();
            } else if (options.joints == JointOutput::kMovingAverage) {
                if (js.mafs.size() <= maf || js.mafs[maf].size() == 0) continue;
                o.position = js.mafs[maf].position();
                o.covariance = js.filter->covariance().topLeftCorner<3, 3>();
            } else if (options.joints == JointOutput::kAlphaBeta) {
                if (!js.alpha_beta) continue;
                const double dt = std::min(ToSeconds(newest_ns_ - js.alpha_beta_ns), config_.joint_report_timeout_s);
                o.position = js.alpha_beta->position() + js.alpha_beta->velocity() * dt;
                o.covariance = js.filter->covariance().topLeftCorner<3, 3>();
            } else {
                Eigen::Vector3d sum = Eigen::Vector3d::Zero();
                int n = 0;
                for (const auto& v : js.views)
                    if (v.t >= view_from) sum += v.p, ++n;
                if (n == 0) continue;
                o.position = sum / n;
                o.covariance = js.filter->covariance().topLeftCorner<3, 3>();
            }
            o.valid = true;
            o.confidence = 1.0f;
        }
        if (s.CountValid() < config_.min_reported_joints) continue;  // coasting, nothing current to show
        double top = -std::numeric_limits<double>::infinity();
        for (const Joint3D& o : s.joints)
            if (o.valid) top = std::max(top, o.position.z());
        t.fallen = config_.fallen_height_m > 0 && top < config_.fallen_height_m;
        const Eigen::Vector3d c = tr.centroid.position();
        t.position = Eigen::Vector3d(c.x(), c.y(), 0.0);
        t.skeleton = s;
        t.confidence = std::min(1.0f, static_cast<float>(tr.hits) / (3.0f * config_.confirm_hits));
        out.push_back(std::move(t));
    }
    return out;
}

}  // namespace percept::track
