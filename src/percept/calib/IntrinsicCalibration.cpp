#include "percept/calib/IntrinsicCalibration.hpp"

#include "percept/calib/internal/OpenCvBridge.hpp"
#include "percept/core/Error.hpp"

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace percept::calib {
namespace {

constexpr int kCellsX = 8, kCellsY = 6;

struct Candidate {
    std::size_t index;
    std::set<int> cells;
    int tilt_bin;  // magnitude (4 bins) x direction (4 quadrants), -1: near fronto-parallel
    double tilt_deg;
};

int TiltBin(const Isometry3d& T_cam_board, double& tilt_deg) {
    const Eigen::Vector3d n = T_cam_board.linear().col(2);  // board z in the camera
    tilt_deg = std::acos(std::clamp(std::abs(n.z()), 0.0, 1.0)) * 180.0 / M_PI;
    if (tilt_deg < 10) return -1;
    const int magnitude = tilt_deg < 20 ? 0 : tilt_deg < 30 ? 1 : tilt_deg < 45 ? 2 : 3;
    const int quadrant = (n.x() >= 0 ? 1 : 0) + (n.y() >= 0 ? 2 : 0);
    return magnitude * 4 + quadrant;
}

double MeanCornerDistance(const BoardDetection& a, const BoardDetection& b) {
    double sum = 0;
    int n = 0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < a.ids.size(); ++i) {
        while (j < b.ids.size() && b.ids[j] < a.ids[i]) ++j;
        if (j < b.ids.size() && b.ids[j] == a.ids[i]) {
            sum += (a.pixels[i] - b.pixels[j]).norm();
            ++n;
        }
    }
    return n >= 4 ? sum / n : 1e9;
}

}  // namespace

DistortionModel ParseDistortionModel(const std::string& name) {
    if (name == "none") return DistortionModel::kNone;
    if (name == "plumb_bob") return DistortionModel::kPlumbBob;
    if (name == "rational") return DistortionModel::kRational;
    PERCEPT_THROW("unknown distortion model '{}'; expected none, plumb_bob or rational", name);
}

const char* ToString(DistortionModel model) {
    switch (model) {
        case DistortionModel::kNone: return "none";
        case DistortionModel::kPlumbBob: return "plumb_bob";
        case DistortionModel::kRational: return "rational";
    }
    return "?";
}

Isometry3d EstimateBoardPose(const BoardSpec& board, const Intrinsics& intrinsics,
                             const BoardDetection& detection) {
    PERCEPT_ENSURE(detection.size() >= 4, "a board pose needs at least 4 corners, got {}", detection.size());
    const auto object = internal::ObjectPoints(board, detection);
    const auto image = internal::ImagePoints(detection);
    // Collinear corners (one row of a partial ChArUco view) give no pose.
    std::set<int> rows, cols;
    for (int id : detection.ids) {
        rows.insert(id / board.InnerCornersX());
        cols.insert(id % board.InnerCornersX());
    }
    PERCEPT_ENSURE(rows.size() >= 2 && cols.size() >= 2, "the {} corners found lie on one line of the board",
                   detection.size());
    const cv::Mat K = internal::CameraMatrix(intrinsics), dist = internal::DistortionVector(intrinsics);
    cv::Mat rvec, tvec;
    cv::solvePnP(object, image, K, dist, rvec, tvec, false, cv::SOLVEPNP_IPPE);
    cv::solvePnPRefineLM(object, image, K, dist, rvec, tvec);
    const Isometry3d T = internal::ToIsometry(rvec, tvec);
    PERCEPT_ENSURE(T.translation().z() > 0, "the board would lie behind the camera");
    // Seen from the front, the board's z axis (into the board) points away from the camera.
    PERCEPT_ENSURE(T.linear().col(2).dot(T.translation()) > 0,
                   "the board faces away from the camera: its corners are mirrored (a board printed "
                   "mirrored or seen from behind)");
    return T;
}

double ReprojectionRms(const BoardSpec& board, const Intrinsics& intrinsics,
                       const BoardDetection& detection, const Isometry3d& T_cam_board) {
    double sum = 0;
    for (std::size_t i = 0; i < detection.size(); ++i) {
        const Eigen::Vector3d p = T_cam_board * board.Corner(detection.ids[i]);
        sum += p.z() > 0 ? (intrinsics.Project(p) - detection.pixels[i]).squaredNorm() : 1e6;
    }
    return detection.size() > 0 ? std::sqrt(sum / static_cast<double>(detection.size())) : 0.0;
}

IntrinsicsResult CalibrateIntrinsics(const BoardSpec& board, int width, int height,
                                     const std::vector<BoardDetection>& detections,
                                     const IntrinsicsOptions& options) {
    PERCEPT_ENSURE(width > 0 && height > 0, "image size {}x{}", width, height);
    IntrinsicsResult result;
    result.views.resize(detections.size());
    // A guess for the tilt of each view: a 60-degree lens at the image centre.
    const double f_guess = 0.87 * std::max(width, height);
    const Intrinsics guess(width, height, f_guess, f_guess, (width - 1) / 2.0, (height - 1) / 2.0);
    std::vector<Candidate> candidates;
    int with_board = 0;
    for (std::size_t i = 0; i < detections.size(); ++i) {
        result.views[i].index = i;
        const auto& d = detections[i];
        if (d.empty()) {
            result.views[i].why_not = d.reason.empty() ? "no board" : d.reason;
            continue;
        }
        ++with_board;
        if (static_cast<int>(d.size()) < options.min_corners) {
            result.views[i].why_not = fmt::format("{} corners (fewer than {})", d.size(), options.min_corners);
            continue;
        }
        Candidate c{i, {}, -1, 0};
        try {
            c.tilt_bin = TiltBin(EstimateBoardPose(board, guess, d), c.tilt_deg);
        } catch (const Error& e) {
            result.views[i].why_not = e.what();
            continue;
        }
        result.views[i].tilt_deg = c.tilt_deg;
        for (const auto& p : d.pixels) {
            const int cx = std::clamp(static_cast<int>(p.x() * kCellsX / width), 0, kCellsX - 1);
            const int cy = std::clamp(static_cast<int>(p.y() * kCellsY / height), 0, kCellsY - 1);
            c.cells.insert(cy * kCellsX + cx);
        }
        candidates.push_back(std::move(c));
    }
    PERCEPT_ENSURE(static_cast<int>(candidates.size()) >= options.min_views,
                   "{} of {} images show the board well enough ({} with a board at all); a calibration "
                   "needs at least {}: move the board through the whole image, tilted up to 45 degrees",
                   candidates.size(), detections.size(), with_board, options.min_views);

    // Greedy selection: most new image cells, a new tilt bin counts as 3 cells; near-duplicates
    // (corners within 1% of the image diagonal of a chosen view) are skipped.
    const double duplicate_px = 0.01 * std::hypot(width, height);
    std::vector<std::size_t> chosen;  // indices into candidates
    std::set<int> covered, bins;
    std::vector<bool> taken(candidates.size(), false);
    while (static_cast<int>(chosen.size()) < options.max_views) {
        int best = -1;
        double best_value = -1;
        for (std::size_t k = 0; k < candidates.size(); ++k) {
            if (taken[k]) continue;
            bool duplicate = false;
            for (std::size_t j : chosen) {
                if (MeanCornerDistance(detections[candidates[k].index], detections[candidates[j].index]) < duplicate_px) {
                    duplicate = true;
                    break;
                }
            }
            if (duplicate) {
                taken[k] = true;
                result.views[candidates[k].index].why_not = "duplicate of a chosen view";
                continue;
            }
            double value = 0;
            for (int cell : candidates[k].cells) value += covered.count(cell) ? 0 : 1;
            if (candidates[k].tilt_bin >= 0 && !bins.count(candidates[k].tilt_bin)) value += 3;
            value += 0.01 * candidates[k].tilt_deg / 45.0;  // ties: the more tilted view
            if (value > best_value) {
                best_value = value;
                best = static_cast<int>(k);
            }
        }
        if (best < 0) break;
        taken[static_cast<std::size_t>(best)] = true;
        chosen.push_back(static_cast<std::size_t>(best));
        covered.insert(candidates[best].cells.begin(), candidates[best].cells.end());
        if (candidates[best].tilt_bin >= 0) bins.insert(candidates[best].tilt_bin);
    }
    for (std::size_t k = 0; k < candidates.size(); ++k) {
        if (!taken[k]) result.views[candidates[k].index].why_not = "not selected (enough views)";
    }
    double max_tilt = 0;
    for (std::size_t j : chosen) max_tilt = std::max(max_tilt, candidates[j].tilt_deg);
    PERCEPT_ENSURE(max_tilt >= 10.0,
                   "every view holds the board nearly fronto-parallel (the most tilted: {:.1f} degrees): "
                   "the focal length cannot be told from the distance; tilt the board 20-45 degrees "
                   "in several views",
                   max_tilt);

    int flags = 0;
    if (options.model == DistortionModel::kNone) {
        flags |= cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3;
    } else if (options.model == DistortionModel::kRational) {
        flags |= cv::CALIB_RATIONAL_MODEL;
    }
    auto solve = [&](const std::vector<std::size_t>& used, Intrinsics& k, std::vector<double>& sigmas) {
        std::vector<std::vector<cv::Point3f>> object;
        std::vector<std::vector<cv::Point2f>> image;
        for (std::size_t j : used) {
            object.push_back(internal::ObjectPoints(board, detections[candidates[j].index]));
            image.push_back(internal::ImagePoints(detections[candidates[j].index]));
        }
        cv::Mat K, dist, std_intrinsics, std_extrinsics, per_view;
        std::vector<cv::Mat> rvecs, tvecs;
        double rms = 0;
        try {
            rms = cv::calibrateCamera(object, image, cv::Size(width, height), K, dist, rvecs, tvecs,
                                      std_intrinsics, std_extrinsics, per_view, flags,
                                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-9));
        } catch (const cv::Exception& e) {
            PERCEPT_THROW("the intrinsics solve failed: {}", e.what());
        }
        k = internal::FromOpenCv(width, height, K, dist);
        sigmas.clear();
        const int n = options.model == DistortionModel::kRational ? 12 : options.model == DistortionModel::kPlumbBob ? 9 : 4;
        for (int i = 0; i < std::min(n, std_intrinsics.rows); ++i) sigmas.push_back(std_intrinsics.at<double>(i));
        return rms;
    };
    std::vector<double> sigmas;
    Intrinsics k;
    solve(chosen, k, sigmas);
    // Per-view errors in this model; drop the outliers and solve again.
    auto view_rms = [&](std::size_t index) {
        try {
            return ReprojectionRms(board, k, detections[index], EstimateBoardPose(board, k, detections[index]));
        } catch (const Error&) {
            return 1e9;
        }
    };
    std::vector<double> errors;
    for (std::size_t j : chosen) errors.push_back(view_rms(candidates[j].index));
    std::vector<double> sorted = errors;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    const double limit = std::max(1.0, options.outlier_factor * median);
    std::vector<std::size_t> kept;
    for (std::size_t m = 0; m < chosen.size(); ++m) {
        if (errors[m] <= limit) {
            kept.push_back(chosen[m]);
        } else {
            result.views[candidates[chosen[m]].index].why_not = fmt::format("outlier ({:.2f} px)", errors[m]);
        }
    }
    PERCEPT_ENSURE(static_cast<int>(kept.size()) >= options.min_views,
                   "only {} views fit one lens model (median error {:.2f} px); the detections disagree",
                   kept.size(), median);
    if (kept.size() != chosen.size()) solve(kept, k, sigmas);

    result.intrinsics = k;
    result.sigmas = sigmas;
    double sum = 0;
    std::size_t corners = 0;
    std::set<int> cells;
    for (std::size_t j : kept) {
        auto& view = result.views[candidates[j].index];
        view.used = true;
        view.why_not.clear();
        result.max_tilt_deg = std::max(result.max_tilt_deg, candidates[j].tilt_deg);
        cells.insert(candidates[j].cells.begin(), candidates[j].cells.end());
    }
    for (auto& view : result.views) {
        const auto& d = detections[view.index];
        if (d.size() < 4) continue;
        view.rms_px = view_rms(view.index);
        if (view.used) {
            sum += view.rms_px * view.rms_px * static_cast<double>(d.size());
            corners += d.size();
        }
    }
    result.used_views = static_cast<int>(kept.size());
    result.rms_px = std::sqrt(sum / static_cast<double>(corners));
    result.coverage = static_cast<double>(cells.size()) / (kCellsX * kCellsY);
    return result;
}

}  // namespace percept::calib
