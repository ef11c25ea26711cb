#include "percept/calib/NetworkCalibration.hpp"

#include "percept/calib/IntrinsicCalibration.hpp"
#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <set>

namespace percept::calib {
namespace {

using Pose6 = std::array<double, 6>;  // angle-axis, translation

Pose6 ToPose6(const Isometry3d& T) {
    Pose6 out{};
    const Eigen::AngleAxisd aa(T.linear());
    const Eigen::Vector3d v = aa.axis() * aa.angle();
    for (int i = 0; i < 3; ++i) {
        out[static_cast<std::size_t>(i)] = v(i);
        out[static_cast<std::size_t>(i + 3)] = T.translation()(i);
    }
    return out;
}

Isometry3d FromPose6(const Pose6& p) {
    const Eigen::Vector3d v(p[0], p[1], p[2]);
    const double angle = v.norm();
    Isometry3d T = Isometry3d::Identity();
    if (angle > 1e-15) T.linear() = Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
    T.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
    return T;
}

// Reprojection of one board corner: the board at T_ref_board, the camera at T_ref_cam, the
// camera's pinhole and rational distortion model (Intrinsics::Project).
struct CornerCost {
    CornerCost(const Eigen::Vector3d& corner, const Eigen::Vector2d& pixel, const Intrinsics& k)
        : corner_(corner), pixel_(pixel), k_(k) {}

    template <typename T>
    bool operator()(const T* cam, const T* board, T* residual) const {
        const T p[3] = {T(corner_.x()), T(corner_.y()), T(corner_.z())};
        T q[3];
        ceres::AngleAxisRotatePoint(board, p, q);
        const T d[3] = {q[0] + board[3] - cam[3], q[1] + board[4] - cam[4], q[2] + board[5] - cam[5]};
        const T inverse[3] = {-cam[0], -cam[1], -cam[2]};
        T c[3];
        ceres::AngleAxisRotatePoint(inverse, d, c);
        if (c[2] <= T(1e-6)) {
            residual[0] = residual[1] = T(1e3);
            return true;
        }
        const T x = c[0] / c[2], y = c[1] / c[2];
        const auto& k = k_.distortion();
        const T r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
        const T radial = (T(1) + k[0] * r2 + k[1] * r4 + k[4] * r6) / (T(1) + k[5] * r2 + k[6] * r4 + k[7] * r6);
        const T xd = x * radial + T(2 * k[2]) * x * y + k[3] * (r2 + T(2) * x * x);
        const T yd = y * radial + k[2] * (r2 + T(2) * y * y) + T(2 * k[3]) * x * y;
        residual[0] = T(k_.fx()) * xd + T(k_.cx()) - T(pixel_.x());
        residual[1] = T(k_.fy()) * yd + T(k_.cy()) - T(pixel_.y());
        return true;
    }

    Eigen::Vector3d corner_;
    Eigen::Vector2d pixel_;
    Intrinsics k_;
};

struct View {
    std::size_t camera;
    std::size_t placement;  // index into the placement list
    const BoardView* source;
    Isometry3d T_cam_board;
    bool used = true;
    double rms = 0;
};

// The candidate closest to all others (rotation in degrees + translation in cm): robust to a
// minority of wrong PnP solutions.
Isometry3d Medoid(const std::vector<Isometry3d>& candidates) {
    std::size_t best = 0;
    double best_cost = 1e300;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        double cost = 0;
        for (const auto& other : candidates) {
            cost += std::min(10.0, RotationDistance(candidates[i], other) * 180.0 / M_PI +
                                       100.0 * TranslationDistance(candidates[i], other));
        }
        if (cost < best_cost) {
            best_cost = cost;
            best = i;
        }
    }
    return candidates[best];
}

}  // namespace

std::vector<std::string> NetworkResult::unconnected() const {
    std::vector<std::string> out;
    for (const auto& c : cameras) {
        if (!c.connected) out.push_back(c.id);
    }
    return out;
}

Isometry3d FloorBoardToWorld() {
    Isometry3d T = Isometry3d::Identity();
    T.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
    return T;
}

NetworkResult CalibrateNetwork(const BoardSpec& board, const std::vector<CameraToCalibrate>& cameras,
                               const std::vector<BoardView>& views_in, const NetworkOptions& options) {
    board.Validate();
    PERCEPT_ENSURE(!cameras.empty(), "no cameras to calibrate");
    PERCEPT_ENSURE(board.OrientationUnique(),
                   "board {}: a chessboard with an even number of squares on both sides, or an odd number "
                   "on both, looks the same turned by 180 degrees, so two cameras may number its corners "
                   "differently; use one with an odd and an even count (e.g. 9x6 inner corners) or ChArUco",
                   board.ToString());
    std::map<std::string, std::size_t> camera_index;
    for (std::size_t i = 0; i < cameras.size(); ++i) {
        PERCEPT_ENSURE(camera_index.emplace(cameras[i].id, i).second, "camera '{}' is listed twice", cameras[i].id);
    }
    const std::string ref_id = options.reference.empty() ? cameras.front().id : options.reference;
    PERCEPT_ENSURE(camera_index.count(ref_id), "the reference camera '{}' is not in the network", ref_id);
    const std::size_t ref = camera_index.at(ref_id);

    NetworkResult result;
    result.cameras.resize(cameras.size());
    for (std::size_t i = 0; i < cameras.size(); ++i) result.cameras[i].id = cameras[i].id;

    // Views with a pose from PnP.
    std::map<std::int64_t, std::size_t> placement_index;
    std::vector<View> views;
    for (const auto& v : views_in) {
        const auto it = camera_index.find(v.camera_id);
        PERCEPT_ENSURE(it != camera_index.end(), "a board view of camera '{}', which is not in the network",
                       v.camera_id);
        if (static_cast<int>(v.detection.size()) < options.min_corners) continue;
        Isometry3d T_cam_board;
        try {
            T_cam_board = EstimateBoardPose(board, cameras[it->second].intrinsics, v.detection);
        } catch (const Error& e) {
            result.dropped.push_back({v.camera_id, v.placement, 0.0, e.what()});
            continue;
        }
        const auto [pit, added] = placement_index.emplace(v.placement, placement_index.size());
        views.push_back({it->second, pit->second, &v, T_cam_board});
    }
    // Placements seen by one camera only constrain nothing between cameras: keep them (they
    // still hold that camera's board pose) but they cannot connect.
    std::vector<std::vector<std::size_t>> by_placement(placement_index.size()), by_camera(cameras.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
        by_placement[views[i].placement].push_back(i);
        by_camera[views[i].camera].push_back(i);
    }
    std::size_t shared = 0;
    for (const auto& list : by_placement) shared += list.size() >= 2 ? 1 : 0;
    PERCEPT_ENSURE(shared > 0,
                   "no board placement is seen by two cameras ({} views of {} placements): hold the board "
                   "where two cameras see it at once",
                   views.size(), placement_index.size());

    // Initial poses: breadth-first from the reference over shared placements, each pose the
    // medoid of the candidates from the already posed neighbours.
    std::vector<std::optional<Isometry3d>> T_ref_cam(cameras.size()), T_ref_board(placement_index.size());
    T_ref_cam[ref] = Isometry3d::Identity();
    bool grew = true;
    while (grew) {
        grew = false;
        for (std::size_t p = 0; p < by_placement.size(); ++p) {
            if (T_ref_board[p]) continue;
            std::vector<Isometry3d> candidates;
            for (std::size_t vi : by_placement[p]) {
                if (T_ref_cam[views[vi].camera]) candidates.push_back(*T_ref_cam[views[vi].camera] * views[vi].T_cam_board);
            }
            if (!candidates.empty()) {
                T_ref_board[p] = Medoid(candidates);
                grew = true;
            }
        }
        for (std::size_t c = 0; c < cameras.size(); ++c) {
            if (T_ref_cam[c]) continue;
            std::vector<Isometry3d> candidates;
            for (std::size_t vi : by_camera[c]) {
                const auto& pose = T_ref_board[views[vi].placement];
                if (pose && by_placement[views[vi].placement].size() >= 2) {
                    candidates.push_back(*pose * views[vi].T_cam_board.inverse());
                }
            }
            if (!candidates.empty()) {
                T_ref_cam[c] = Medoid(candidates);
                grew = true;
            }
        }
    }
    PERCEPT_ENSURE(std::count_if(T_ref_cam.begin(), T_ref_cam.end(), [](const auto& t) { return t.has_value(); }) >= 2,
                   "the reference camera '{}' shares no board placement with another camera", ref_id);

    std::vector<Pose6> cam_params(cameras.size()), board_params(placement_index.size());
    for (std::size_t c = 0; c < cameras.size(); ++c) {
        if (T_ref_cam[c]) cam_params[c] = ToPose6(*T_ref_cam[c]);
    }
    for (std::size_t p = 0; p < board_params.size(); ++p) {
        if (T_ref_board[p]) board_params[p] = ToPose6(*T_ref_board[p]);
    }

    const auto start = std::chrono::steady_clock::now();
    auto usable = [&](const View& v) { return v.used && T_ref_cam[v.camera] && T_ref_board[v.placement]; };
    auto view_rms = [&](const View& v) {
        const Isometry3d T = FromPose6(cam_params[v.camera]).inverse() * FromPose6(board_params[v.placement]);
        return ReprojectionRms(board, cameras[v.camera].intrinsics, v.source->detection, T);
    };
    std::unique_ptr<ceres::Problem> problem;
    ceres::Solver::Summary summary;
    for (int round = 0; round < 3; ++round) {
        problem = std::make_unique<ceres::Problem>();
        for (const auto& v : views) {
            if (!usable(v)) continue;
            const auto& d = v.source->detection;
            for (std::size_t i = 0; i < d.size(); ++i) {
                auto* cost = new ceres::AutoDiffCostFunction<CornerCost, 2, 6, 6>(
                    new CornerCost(board.Corner(d.ids[i]), d.pixels[i], cameras[v.camera].intrinsics));
                problem->AddResidualBlock(cost, new ceres::HuberLoss(options.huber_px),
                                          cam_params[v.camera].data(), board_params[v.placement].data());
            }
        }
        problem->SetParameterBlockConstant(cam_params[ref].data());
        ceres::Solver::Options solver;
        solver.linear_solver_type = options.sparse ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
        solver.max_num_iterations = options.max_iterations;
        solver.num_threads = 1;
        solver.logging_type = ceres::SILENT;
        solver.function_tolerance = 1e-10;
        solver.parameter_tolerance = 1e-10;
        ceres::Solve(solver, problem.get(), &summary);
        result.iterations += static_cast<int>(summary.iterations.size());
        PERCEPT_ENSURE(summary.IsSolutionUsable(), "the network solve failed: {}", summary.message);

        // Outlier views: drop and solve again.
        std::vector<double> errors;
        for (auto& v : views) {
            if (!usable(v)) continue;
            v.rms = view_rms(v);
            errors.push_back(v.rms);
        }
        std::sort(errors.begin(), errors.end());
        const double limit = std::max(options.max_view_rms_px, 4.0 * errors[errors.size() / 2]);
        bool dropped_any = false;
        for (auto& v : views) {
            if (usable(v) && v.rms > limit) {
                v.used = false;
                dropped_any = true;
                result.dropped.push_back({v.source->camera_id, v.source->placement, v.rms,
                                          fmt::format("{:.2f} px after the joint solve (limit {:.2f})", v.rms, limit)});
                ++result.cameras[v.camera].dropped;
            }
        }
        // A placement left with one view no longer ties cameras together, and with two views
        // the solve cannot tell which was wrong: drop the remaining one too, and say so.
        for (std::size_t p = 0; p < by_placement.size() && dropped_any; ++p) {
            std::vector<std::size_t> left;
            bool lost = false;
            for (std::size_t vi : by_placement[p]) {
                if (usable(views[vi])) left.push_back(vi);
                else if (!views[vi].used) lost = true;
            }
            if (lost && left.size() == 1) {
                View& v = views[left.front()];
                v.used = false;
                result.dropped.push_back({v.source->camera_id, v.source->placement, view_rms(v),
                                          "the other view of its placement was dropped (two views cannot tell "
                                          "which one is wrong)"});
                ++result.cameras[v.camera].dropped;
            }
        }
        if (!dropped_any) break;
    }
    result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    // Per-camera report.
    std::vector<double> sum(cameras.size(), 0.0);
    std::vector<std::size_t> corners(cameras.size(), 0);
    double total = 0;
    std::size_t total_corners = 0;
    std::set<std::size_t> used_placements;
    for (const auto& v : views) {
        if (!usable(v)) continue;
        const double n = static_cast<double>(v.source->detection.size());
        const double rms = view_rms(v);
        sum[v.camera] += rms * rms * n;
        corners[v.camera] += v.source->detection.size();
        total += rms * rms * n;
        total_corners += v.source->detection.size();
        ++result.cameras[v.camera].views;
        used_placements.insert(v.placement);
    }
    for (std::size_t c = 0; c < cameras.size(); ++c) {
        auto& report = result.cameras[c];
        report.connected = T_ref_cam[c].has_value() && report.views > 0;
        if (!report.connected) continue;
        report.T_ref_cam = FromPose6(cam_params[c]);
        report.rms_px = corners[c] ? std::sqrt(sum[c] / static_cast<double>(corners[c])) : 0.0;
    }
    result.rms_px = total_corners ? std::sqrt(total / static_cast<double>(total_corners)) : 0.0;
    for (const auto& [id, p] : placement_index) {
        if (used_placements.count(p)) {
            result.placements.push_back(id);
            result.T_ref_board.push_back(FromPose6(board_params[p]));
        }
    }

    if (options.covariance) {
        ceres::Covariance::Options cov_options;
        cov_options.algorithm_type = ceres::SPARSE_QR;
        ceres::Covariance covariance(cov_options);
        std::vector<std::pair<const double*, const double*>> blocks;
        for (std::size_t c = 0; c < cameras.size(); ++c) {
            if (c != ref && result.cameras[c].connected) blocks.emplace_back(cam_params[c].data(), cam_params[c].data());
        }
        const double dof = std::max(1.0, static_cast<double>(summary.num_residuals - summary.num_effective_parameters));
        const double variance = 2.0 * summary.final_cost / dof;  // of one residual, in px^2
        if (!blocks.empty() && covariance.Compute(blocks, problem.get())) {
            for (std::size_t c = 0; c < cameras.size(); ++c) {
                if (c == ref || !result.cameras[c].connected) continue;
                double cov[36];
                covariance.GetCovarianceBlock(cam_params[c].data(), cam_params[c].data(), cov);
                const double rot = (cov[0] + cov[7] + cov[14]) * variance;
                const double pos = (cov[21] + cov[28] + cov[35]) * variance;
                result.cameras[c].sigma_rotation_deg = std::sqrt(std::max(0.0, rot)) * 180.0 / M_PI;
                result.cameras[c].sigma_position_mm = std::sqrt(std::max(0.0, pos)) * 1000.0;
            }
        } else if (!blocks.empty()) {
            log::Warn("calibrate: the pose covariance could not be computed (a rank-deficient solve)");
        }
    }
    return result;
}

}  // namespace percept::calib
