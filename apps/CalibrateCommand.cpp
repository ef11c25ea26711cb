// percept calibrate board | intrinsics | network | simulate: the camera network's calibration
// from recordings of a board (docs/calibration.md).
#include "Commands.hpp"
#include "Paths.hpp"

#include "percept/calib/Board.hpp"
#include "percept/calib/BoardSimulation.hpp"
#include "percept/calib/Detection.hpp"
#include "percept/calib/Floor.hpp"
#include "percept/calib/IntrinsicCalibration.hpp"
#include "percept/calib/NetworkCalibration.hpp"
#include "percept/calib/PeopleRefinement.hpp"
#include "percept/calib/Report.hpp"
#include "percept/core/Error.hpp"
#include "percept/detect/FrameDetector.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/Recording.hpp"
#include "percept/sim/Scenario.hpp"
#include "percept/sim/Simulator.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;
using namespace percept::calib;

constexpr const char* kBoardHelp =
    "the board: chessboard:COLSxROWS:SQUARE_M (inner corners) or charuco:COLSxROWS:SQUARE_M:MARKER_M[:DICT] (squares)";

struct BoardOptions {
    std::string board, out;
    bool overwrite = false;
};

struct Common {
    std::string recording, board, out, report_dir, stream = "auto";
    std::vector<std::string> images;  // ID=PATTERN (network) or PATTERN (intrinsics)
    int step = 1;
    bool overwrite = false, quiet = false, no_sector_retry = false;
};

struct IntrinsicsCmd {
    Common common;
    std::string camera, model = "plumb_bob";
    int max_views = IntrinsicsOptions{}.max_views;
};

struct NetworkCmd {
    Common common;
    std::string reference, compare_to;
    double floor_at_s = -1, sync_ms = 20, max_view_rms_px = NetworkOptions{}.max_view_rms_px;
    bool floor_from_depth = false;
    std::string floor_x = "columns";
    double size_tolerance = 0.05;
};

struct RefineCmd {
    std::string recording, network, out, reference;
    double near_side_m = RefinementOptions{}.near_side_m;
    int step = 1;
    bool overwrite = false, no_floor = false, quiet = false;
};

struct SimulateCmd {
    std::string scenario = "office-4cam", board = "chessboard:8x5:0.15", out, sweep, stream = "color";
    int placements = 30;
    std::uint64_t seed = 1;
    bool overwrite = false;
};

void RefuseOverwrite(const std::string& out, bool overwrite) {
    if (fs::exists(out) && !overwrite) {
        PERCEPT_THROW("{} exists; pass --overwrite to replace it", out);
    }
}

// The files a pattern names: wildcards (* ? [..]) in the file name only, sorted by name.
std::vector<fs::path> Glob(const std::string& pattern) {
    const fs::path p(pattern);
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    const std::string name = p.filename().string();
    std::vector<fs::path> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        if (e.is_regular_file() && fnmatch(name.c_str(), e.path().filename().c_str(), 0) == 0) out.push_back(e.path());
    }
    if (ec) PERCEPT_THROW("--images {}: cannot list {}: {}", pattern, dir.string(), ec.message());
    std::sort(out.begin(), out.end());
    if (out.empty()) PERCEPT_THROW("--images {}: no file matches", pattern);
    return out;
}

// Checks that exactly one of --recording and --images is given.
void RequireOneSource(const Common& o) {
    if (o.recording.empty() == o.images.empty()) {
        PERCEPT_THROW("give either --recording DIR or --images, not {}", o.recording.empty() ? "neither" : "both");
    }
}

// Which image of a camera the board is seen in.
bool UseIr(const CameraInfo& cam, const std::string& stream) {
    if (stream == "color") {
        if (!(cam.has_color && cam.color)) PERCEPT_THROW("camera '{}' has no colour stream", cam.id);
        return false;
    }
    if (stream == "ir") {
        if (!(cam.has_ir && cam.depth)) PERCEPT_THROW("camera '{}' has no IR stream", cam.id);
        return true;
    }
    if (!(stream == "auto")) PERCEPT_THROW("--stream must be auto, color or ir, not '{}'", stream);
    return !(cam.has_color && cam.color);
}

struct Seen {
    std::string camera;
    Stamp stamp = 0;
    std::int64_t index = 0;
    BoardDetection detection;
    DepthImage depth;  // kept for the size check (RGB-D cameras)
};

// Each depth camera's floor: RANSAC planes (the people detector's ground estimation, its
// height prior from the calibration at hand) over frames, then their median.
class FloorCollector {
public:
    explicit FloorCollector(const NetworkInfo& network) {
        for (const auto& c : network.cameras) {
            if (c.mount != Mount::kFixed || !c.has_depth || !c.depth) continue;
            detect::PeopleDetectorConfig dc;
            dc.ground.camera_height_prior_m = c.T_world_cam.translation().z();
            detectors_[c.id] = std::make_unique<detect::FrameDetector>(*c.depth, c.depth_unit_m, dc, nullptr,
                                                                       detect::ImageKind::kNone);
        }
    }
    bool Has(const std::string& id) const { return detectors_.count(id) > 0; }
    std::size_t cameras() const { return detectors_.size(); }
    /// Detects in the frame's depth, keeps its floor; the result for the caller's use.
    std::optional<detect::DetectResult> Add(const Frame& frame) {
        const auto it = detectors_.find(frame.camera_id);
        if (it == detectors_.end() || frame.depth.empty()) return std::nullopt;
        detect::DetectResult r = it->second->Detect(frame, std::nullopt);
        if (r.plane && (r.ground == detect::GroundStatus::kEstimated || r.ground == detect::GroundStatus::kTracked)) {
            planes_[frame.camera_id].push_back(*r.plane);
        }
        return r;
    }
    std::map<std::string, detect::Plane> Floors() const {
        std::map<std::string, detect::Plane> out;
        for (const auto& [id, list] : planes_) {
            if (const auto p = MedianPlane(list)) out[id] = *p;
        }
        return out;
    }

private:
    std::map<std::string, std::unique_ptr<detect::FrameDetector>> detectors_;
    std::map<std::string, std::vector<detect::Plane>> planes_;
};

// Detects the board in every `step`-th frame of the selected cameras (and, with `floors`, the
// floor in the first 30 depth frames and every 10th after).
std::vector<Seen> DetectAll(const Common& o, const BoardSpec& board, const std::vector<std::string>& cameras,
                            const NetworkInfo& network, bool keep_depth, FloorCollector* floors = nullptr) {
    if (!(o.step >= 1)) PERCEPT_THROW("--step must be at least 1, not {}", o.step);
    io::RecordingReaderOptions ro;
    ro.cameras = cameras;
    ro.skip_unreadable = true;
    ro.load_depth = keep_depth;
    io::RecordingReader reader(o.recording, ro);
    DetectorOptions detector_options;
    detector_options.sector_retry = !o.no_sector_retry;
    const BoardDetector detector(board, detector_options);
    std::map<std::string, std::int64_t> count;
    std::vector<Seen> out;
    std::size_t frames = 0;
    while (auto frame = reader.Next()) {
        const std::int64_t n = count[frame->camera_id]++;
        if (floors && (n < 30 || n % 10 == 0)) floors->Add(*frame);
        if (n % o.step != 0) continue;
        const CameraInfo& cam = *network.Find(frame->camera_id);
        const bool ir = UseIr(cam, o.stream);
        Image<std::uint8_t> gray;
        if (ir && !frame->ir.empty()) gray = IrToGray(frame->ir);
        else if (!ir && !frame->color.empty()) gray = ToGray(frame->color);
        if (gray.empty()) continue;
        Seen s{frame->camera_id, frame->stamp_ns, frame->index, detector.Detect(gray.View()), {}};
        if (keep_depth && !s.detection.empty()) s.depth = std::move(frame->depth);
        out.push_back(std::move(s));
        if (!o.quiet && ++frames % 50 == 0) std::cerr << fmt::format("calibrate: {} frames searched\r", frames);
    }
    if (!o.quiet && frames >= 50) std::cerr << '\n';
    if (reader.skipped_frames() > 0) {
        std::cerr << fmt::format("calibrate: {} unreadable frames skipped\n", reader.skipped_frames());
    }
    return out;
}

// The board in each of a camera's image files; file i is placement i (stamp i seconds).
std::vector<Seen> DetectInFiles(const std::string& camera, const std::vector<fs::path>& files, const BoardSpec& board,
                                const Common& o, int& width, int& height) {
    DetectorOptions options;
    options.sector_retry = !o.no_sector_retry;
    const BoardDetector detector(board, options);
    std::vector<Seen> out;
    for (std::size_t i = 0; i < files.size(); ++i) {
        const auto gray = io::ReadImage8(files[i], {width, height});  // every file of a camera: one size
        width = gray.width();
        height = gray.height();
        Seen s{camera, static_cast<Stamp>(i) * 1'000'000'000LL, static_cast<std::int64_t>(i), detector.Detect(gray.View()), {}};
        if (s.detection.empty() && !o.quiet) std::cerr << fmt::format("calibrate: {}: {}\n", files[i].string(), s.detection.reason);
        out.push_back(std::move(s));
    }
    return out;
}

void PrintIntrinsics(const std::string& camera, const char* stream, const IntrinsicsResult& r, std::size_t frames,
                     DistortionModel model) {
    const auto& k = r.intrinsics;
    std::cout << fmt::format("{} {} intrinsics ({}): {} of {} frames used, RMS {:.3f} px, coverage {:.0f}% of the "
                             "image, tilts up to {:.0f} deg\n",
                             camera, stream, ToString(model), r.used_views, frames, r.rms_px, r.coverage * 100, r.max_tilt_deg);
    std::cout << fmt::format("  fx {:.2f} +- {:.2f}  fy {:.2f} +- {:.2f}  cx {:.2f} +- {:.2f}  cy {:.2f} +- {:.2f}\n",
                             k.fx(), r.sigmas[0], k.fy(), r.sigmas[1], k.cx(), r.sigmas[2], k.cy(), r.sigmas[3]);
    std::cout << fmt::format("  distortion {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f}\n", k.distortion()[0],
                             k.distortion()[1], k.distortion()[2], k.distortion()[3], k.distortion()[4], k.distortion()[5],
                             k.distortion()[6], k.distortion()[7]);
}

// A camera of image files only: colour, no depth, at the world's origin until calibrated.
CameraInfo ImageCamera(const std::string& id, const Intrinsics& k) {
    CameraInfo c;
    c.id = id;
    c.has_depth = false;
    c.has_color = true;
    c.color = k;
    return c;
}

int RunBoard(const BoardOptions& o) {
    const BoardSpec board = ParseBoardSpec(o.board);
    RefuseOverwrite(o.out, o.overwrite);
    WriteBoard(o.out, board);
    std::cout << fmt::format("wrote {}: {} ({} corners), {:.1f} x {:.1f} cm with a one-square margin; print at "
                             "100% and measure a square: it must be {:.1f} mm\n",
                             o.out, board.ToString(), board.CornerCount(), (board.squares_x + 2) * board.square_m * 100,
                             (board.squares_y + 2) * board.square_m * 100, board.square_m * 1000);
    return kOk;
}

int RunIntrinsics(const IntrinsicsCmd& o) {
    const BoardSpec board = ParseBoardSpec(o.common.board);
    RefuseOverwrite(o.common.out, o.common.overwrite);
    RequireOneSource(o.common);
    IntrinsicsOptions options;
    options.model = ParseDistortionModel(o.model);
    options.max_views = o.max_views;
    NetworkInfo network;
    bool ir = false;
    std::vector<Seen> seen;
    int width = 0, height = 0;
    if (!o.common.images.empty()) {
        if (o.common.images.size() != 1) PERCEPT_THROW("intrinsics take one --images PATTERN (one camera)");
        seen = DetectInFiles(o.camera, Glob(o.common.images.front()), board, o.common, width, height);
        network.name = "images";
    } else {
        io::RecordingReader probe(o.common.recording);
        network = probe.network();
        const CameraInfo* cam = network.Find(o.camera);
        if (!(cam)) PERCEPT_THROW("recording {} has no camera '{}'", o.common.recording, o.camera);
        ir = UseIr(*cam, o.common.stream);
        const Intrinsics& factory = ir ? *cam->depth : *cam->color;
        width = factory.width();
        height = factory.height();
        seen = DetectAll(o.common, board, {o.camera}, network, false);
    }
    std::vector<BoardDetection> views;
    for (const auto& s : seen) views.push_back(s.detection);
    const IntrinsicsResult r = CalibrateIntrinsics(board, width, height, views, options);
    const auto& k = r.intrinsics;
    PrintIntrinsics(o.camera, ir ? "IR" : "colour", r, views.size(), options.model);
    if (const CameraInfo* cam = network.Find(o.camera)) {
        std::cout << fmt::format("  was: {}\n", (ir ? *cam->depth : *cam->color).ToString());
    } else {
        network.cameras.push_back(ImageCamera(o.camera, k));
    }
    for (const auto& v : r.views) {
        if (v.used) {
            std::cout << fmt::format("  frame {:>5}: {:.3f} px, tilt {:.0f} deg\n", seen[v.index].index, v.rms_px, v.tilt_deg);
        }
    }
    for (auto& c : network.cameras) {
        if (c.id != o.camera) continue;
        if (ir) c.depth = k;
        else c.color = k;
    }
    network.Validate();
    io::WriteNetworkYaml(o.common.out, network);
    if (!o.common.report_dir.empty()) {
        fs::create_directories(o.common.report_dir);
        std::vector<BoardDetection> used;
        std::vector<Isometry3d> poses;
        for (const auto& v : r.views) {
            if (!v.used) continue;
            used.push_back(views[v.index]);
            poses.push_back(EstimateBoardPose(board, k, views[v.index]));
        }
        io::WriteColor(fs::path(o.common.report_dir) / (o.camera + "-coverage.png"), DrawCoverage(board, k, used, poses));
    }
    std::cout << fmt::format("wrote {} (camera {}'s {} intrinsics)\n", o.common.out, o.camera, ir ? "depth/IR" : "colour");
    return kOk;
}

// The cameras of a network calibration and what they saw: image files (ID=PATTERN; file i of
// every camera is placement i, each camera's intrinsics from its own views first) or a
// recording (its board detections and the floor each depth camera saw).
struct NetworkInput {
    NetworkInfo network;
    std::vector<Seen> seen;
    std::map<std::string, detect::Plane> floors;
    Stamp first_stamp = 0;  // the recording's first frame (image files: 0)
    std::vector<std::string> ids;
    std::vector<CameraToCalibrate> cameras;  // the fixed ones
};

NetworkInput ReadNetworkInput(const NetworkCmd& o, const BoardSpec& board) {
    NetworkInput in;
    if (!o.common.images.empty()) {
        if (o.floor_from_depth || o.floor_at_s >= 0) PERCEPT_THROW("--images: no floor options (the world is the reference camera's frame)");
        for (const std::string& spec : o.common.images) {
            const auto eq = spec.find('=');
            if (eq == std::string::npos || eq == 0) PERCEPT_THROW("--images {}: expected ID=PATTERN, e.g. left=photos/left*.jpg", spec);
            const std::string id = spec.substr(0, eq);
            int width = 0, height = 0;
            auto mine = DetectInFiles(id, Glob(spec.substr(eq + 1)), board, o.common, width, height);
            std::vector<BoardDetection> views;
            for (const auto& v : mine) views.push_back(v.detection);
            const IntrinsicsResult k = CalibrateIntrinsics(board, width, height, views);
            PrintIntrinsics(id, "colour", k, views.size(), DistortionModel::kPlumbBob);
            in.network.cameras.push_back(ImageCamera(id, k.intrinsics));
            in.seen.insert(in.seen.end(), std::make_move_iterator(mine.begin()), std::make_move_iterator(mine.end()));
        }
        in.network.name = "images";
        in.network.Validate();
    } else {
        const io::RecordingReader reader(o.common.recording);
        in.network = reader.network();
        in.first_stamp = reader.FirstStamp();
    }
    for (const auto& c : in.network.cameras) {
        if (c.mount != Mount::kFixed) continue;
        in.ids.push_back(c.id);
        const bool ir = UseIr(c, o.common.stream);
        in.cameras.push_back({c.id, ir ? *c.depth : *c.color});
    }
    if (!(in.cameras.size() >= 2))
        PERCEPT_THROW("the network has {} fixed camera(s); a network calibration needs two or more", in.cameras.size());
    if (o.common.images.empty()) {
        FloorCollector collector(in.network);
        in.seen = DetectAll(o.common, board, in.ids, in.network, true, &collector);
        in.floors = collector.Floors();
    }
    return in;
}

// Placements: detections of different cameras within --sync-ms of the first one (the board
// held still), at most one per camera.
struct Placements {
    std::vector<BoardView> views;
    std::vector<const Seen*> view_seen;  // the frame each view came from (its depth)
    std::vector<Stamp> stamp;            // of each placement
};

Placements GroupPlacements(std::vector<Seen>& seen, const std::vector<std::string>& ids, double sync_ms) {
    std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) { return a.stamp < b.stamp; });
    Placements pl;
    std::map<std::string, int> per_camera;
    std::vector<std::string> in_placement;
    for (const auto& s : seen) {
        if (s.detection.empty()) continue;
        ++per_camera[s.camera];
        const bool same = !pl.stamp.empty() && static_cast<double>(s.stamp - pl.stamp.back()) <= sync_ms * 1e6 &&
                          std::find(in_placement.begin(), in_placement.end(), s.camera) == in_placement.end();
        if (!same) {
            pl.stamp.push_back(s.stamp);
            in_placement.clear();
        }
        in_placement.push_back(s.camera);
        pl.views.push_back({s.camera, static_cast<std::int64_t>(pl.stamp.size() - 1), s.detection});
        pl.view_seen.push_back(&s);
    }
    for (const auto& id : ids)
        if (!per_camera.count(id)) std::cerr << fmt::format("calibrate: camera {} never saw the board\n", id);
    return pl;
}

// The board's printed size against depth: the median ratio over views with depth; a board
// printed at another scale than --board says is an error (nothing is written).
void CheckBoardSize(const NetworkCmd& o, const BoardSpec& board, const NetworkInput& in, const Placements& pl,
                    const NetworkResult& r) {
    std::vector<double> ratios;
    std::map<std::string, std::size_t> index;
    for (std::size_t c = 0; c < in.cameras.size(); ++c) index[in.cameras[c].id] = c;
    std::map<std::int64_t, std::size_t> placement;
    for (std::size_t p = 0; p < r.placements.size(); ++p) placement[r.placements[p]] = p;
    for (std::size_t vi = 0; vi < pl.views.size(); ++vi) {
        const Seen& s = *pl.view_seen[vi];
        const BoardView& v = pl.views[vi];
        const CameraInfo& cam = *in.network.Find(s.camera);
        if (s.depth.empty() || !cam.depth || !placement.count(v.placement)) continue;
        const bool ir = UseIr(cam, o.common.stream);
        const Isometry3d T_imager_board = r.cameras[index[s.camera]].T_ref_cam.inverse() * r.T_ref_board[placement[v.placement]];
        const Isometry3d T_depth_board = ir ? T_imager_board : cam.T_cam_color * T_imager_board;
        const double ratio = BoardDepthRatio(board, *cam.depth, T_depth_board, s.depth, cam.depth_unit_m);
        if (std::isfinite(ratio)) ratios.push_back(ratio);
    }
    if (ratios.size() < 3) return;
    std::sort(ratios.begin(), ratios.end());
    const double ratio = ratios[ratios.size() / 2];
    std::cout << fmt::format("board size against depth ({} views): measured / printed = {:.3f}\n", ratios.size(), ratio);
    if (!(std::abs(ratio - 1.0) <= o.size_tolerance))
        PERCEPT_THROW("the depth cameras see the board {:.0f}% {} than {} says: its squares look {:.1f} mm, not "
                      "{:.1f} mm; measure a printed square and give it in --board; nothing written",
                      std::abs(ratio - 1) * 100, ratio > 1 ? "larger" : "smaller", board.ToString(),
                      board.square_m * ratio * 1000, board.square_m * 1000);
}

// The imager a camera is calibrated with, from its depth frame (identity for IR).
Isometry3d ImagerOffset(const CameraInfo& c, const std::string& stream) {
    return UseIr(c, stream) ? Isometry3d::Identity() : c.T_cam_color;
}

// The world frame: the board laid on the floor (--floor-at), the floor in the depth
// (--floor-from-depth), or the reference camera where the recording put it; and its wording.
std::pair<Isometry3d, std::string> WorldFrame(const NetworkCmd& o, const NetworkInput& in, const Placements& pl,
                                              const NetworkResult& r, const CameraInfo& ref_cam) {
    const std::string& stream = o.common.stream;
    Isometry3d T_world_ref = ref_cam.T_world_cam * ImagerOffset(ref_cam, stream);
    std::string world = o.common.images.empty()
                            ? fmt::format("the reference camera {} kept where the recording's network.yaml puts it", ref_cam.id)
                            : fmt::format("the reference camera {} at the origin (its optical frame: x right, y down, z forward)",
                                          ref_cam.id);
    if (o.floor_from_depth) {
        std::vector<CameraFloor> list;
        for (std::size_t c = 0; c < in.cameras.size(); ++c) {
            const auto f = in.floors.find(in.cameras[c].id);
            if (f == in.floors.end() || !r.cameras[c].connected) continue;
            const CameraInfo& cam = *in.network.Find(in.cameras[c].id);
            list.push_back({cam.id, r.cameras[c].T_ref_cam * ImagerOffset(cam, stream).inverse(), f->second});
        }
        if (list.empty()) PERCEPT_THROW("--floor-from-depth: no camera's depth showed the floor");
        // The solve's frame is the reference camera's imager: its depth camera sits at the offset's inverse.
        T_world_ref = WorldFromFloors(list, ImagerOffset(ref_cam, stream).inverse());
        world = fmt::format("the floor in the depth of {} camera(s) (z up; x along {}'s view, the origin below it)",
                            list.size(), ref_cam.id);
    }
    if (o.floor_at_s >= 0) {
        const Stamp at = in.first_stamp + static_cast<Stamp>(o.floor_at_s * 1e9);
        std::size_t best = r.placements.size();
        double best_dt = 1e300;
        for (std::size_t p = 0; p < r.placements.size(); ++p) {
            const double dt = std::abs(static_cast<double>(pl.stamp[static_cast<std::size_t>(r.placements[p])] - at));
            if (dt < best_dt) {
                best_dt = dt;
                best = p;
            }
        }
        if (!(best < r.placements.size() && best_dt < 1e9)) PERCEPT_THROW("no board placement within 1 s of --floor-at {} s", o.floor_at_s);
        // x along the chosen edge of the board: its columns (board x) or rows (board y), either way.
        Isometry3d turn = Isometry3d::Identity();
        const double yaw = o.floor_x == "columns" ? 0 : o.floor_x == "rows" ? -M_PI / 2 : o.floor_x == "-columns" ? M_PI : M_PI / 2;
        turn.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        T_world_ref = (r.T_ref_board[best] * FloorBoardToWorld() * turn).inverse();
        world = fmt::format("the board on the floor at {:.2f} s (z up, x along the board's {})",
                            static_cast<double>(pl.stamp[static_cast<std::size_t>(r.placements[best])] - in.first_stamp) * 1e-9,
                            o.floor_x);
    }
    return {T_world_ref, world};
}

// Each solved camera placed in the world and printed (with its floor residual and, with
// --compare-to, how far it moved from that calibration); returns the floor residuals.
std::map<std::string, FloorResidual> PlaceCameras(const NetworkCmd& o, const NetworkResult& r, const Isometry3d& T_world_ref,
                                                  const std::string& ref_id, const NetworkInput& in, NetworkInfo& network) {
    std::optional<NetworkInfo> previous;
    if (!o.compare_to.empty()) previous = io::ReadNetworkYaml(o.compare_to);
    std::map<std::string, FloorResidual> floor_residuals;
    for (const auto& rep : r.cameras) {
        for (auto& cam : network.cameras) {
            if (cam.id != rep.id) continue;
            cam.T_world_cam = T_world_ref * rep.T_ref_cam * ImagerOffset(cam, o.common.stream).inverse();
            const Eigen::Vector3d p = cam.T_world_cam.translation();
            std::string line = fmt::format("  {:<8} {:>3} views  RMS {:.3f} px  sigma {:.1f} mm {:.3f} deg  at ({:.3f}, {:.3f}, {:.3f}) m",
                                           rep.id, rep.views, rep.rms_px, rep.sigma_position_mm, rep.sigma_rotation_deg, p.x(),
                                           p.y(), p.z());
            if (const auto f = in.floors.find(rep.id); f != in.floors.end()) {
                const FloorResidual fr = FloorResidualOf(cam.T_world_cam, f->second);
                line += fmt::format("  floor {:.2f} deg {:+.0f} mm", fr.tilt_deg, fr.height_mm);
                floor_residuals[rep.id] = fr;
            }
            if (previous) {
                if (const CameraInfo* old = previous->Find(rep.id); old && previous->Find(ref_id)) {
                    // Relative to the reference camera, so that a different world frame does not count.
                    const CameraInfo& old_ref = *previous->Find(ref_id);
                    const Isometry3d before = old_ref.T_world_cam.inverse() * old->T_world_cam;
                    const Isometry3d after = network.Find(ref_id)->T_world_cam.inverse() * cam.T_world_cam;
                    line += fmt::format("  vs {}: {:.1f} mm {:.3f} deg", o.compare_to, TranslationDistance(before, after) * 1000,
                                        RotationDistance(before, after) * 180 / M_PI);
                }
            }
            std::cout << line << '\n';
        }
    }
    return floor_residuals;
}

void WriteNetworkReport(const fs::path& dir, const NetworkInfo& network, const NetworkResult& r, const std::string& world,
                        const std::map<std::string, FloorResidual>& floor_residuals) {
    fs::create_directories(dir);
    io::WriteColor(dir / "top-view.png", DrawTopView(network));
    nlohmann::json j;
    j["rms_px"] = r.rms_px;
    j["placements"] = r.placements.size();
    j["world"] = world;
    for (const auto& rep : r.cameras) {
        nlohmann::json cam = {{"id", rep.id}, {"views", rep.views}, {"dropped", rep.dropped}, {"rms_px", rep.rms_px},
                              {"sigma_position_mm", rep.sigma_position_mm}, {"sigma_rotation_deg", rep.sigma_rotation_deg}};
        if (const auto f = floor_residuals.find(rep.id); f != floor_residuals.end()) {
            cam["floor_tilt_deg"] = f->second.tilt_deg;
            cam["floor_height_mm"] = f->second.height_mm;
        }
        j["cameras"].push_back(cam);
    }
    std::ofstream(dir / "report.json") << j.dump(2) << '\n';
}

int RunNetwork(const NetworkCmd& o) {
    const BoardSpec board = ParseBoardSpec(o.common.board);
    RefuseOverwrite(o.common.out, o.common.overwrite);
    if (!(o.sync_ms > 0 && o.sync_ms < 1000)) PERCEPT_THROW("--sync-ms must be in (0, 1000), not {}", o.sync_ms);
    RequireOneSource(o.common);
    if (o.floor_from_depth && o.floor_at_s >= 0) PERCEPT_THROW("--floor-at and --floor-from-depth exclude each other");
    if (o.floor_x != "columns" && o.floor_x != "rows" && o.floor_x != "-columns" && o.floor_x != "-rows") {
        PERCEPT_THROW("--floor-x must be columns, rows, -columns or -rows, not '{}'", o.floor_x);
    }
    NetworkInput in = ReadNetworkInput(o, board);
    const Placements pl = GroupPlacements(in.seen, in.ids, o.sync_ms);
    NetworkOptions options;
    options.reference = o.reference;
    options.max_view_rms_px = o.max_view_rms_px;
    const NetworkResult r = CalibrateNetwork(board, in.cameras, pl.views, options);
    for (const auto& d : r.dropped) {
        std::cout << fmt::format("  dropped: {} at placement {}: {}\n", d.camera_id, d.placement, d.reason);
    }
    const auto unconnected = r.unconnected();
    if (!unconnected.empty()) {
        std::string list;
        for (const auto& id : unconnected) list += (list.empty() ? "" : ", ") + id;
        PERCEPT_THROW("camera(s) {} share no board placement with the others (directly or through other cameras): "
                      "hold the board where one of them and a calibrated camera both see it; nothing written",
                      list);
    }
    CheckBoardSize(o, board, in, pl, r);
    const CameraInfo& ref_cam = *in.network.Find(o.reference.empty() ? in.cameras.front().id : o.reference);
    const auto [T_world_ref, world] = WorldFrame(o, in, pl, r, ref_cam);
    std::cout << fmt::format("network: {} cameras, {} placements, RMS {:.3f} px, {} views dropped, solved in {:.2f} s; "
                             "world: {}\n",
                             in.cameras.size(), r.placements.size(), r.rms_px, r.dropped.size(), r.solve_seconds, world);
    NetworkInfo network = in.network;
    const auto floor_residuals = PlaceCameras(o, r, T_world_ref, ref_cam.id, in, network);
    network.Validate();
    io::WriteNetworkYaml(o.common.out, network);
    if (!o.common.report_dir.empty()) WriteNetworkReport(o.common.report_dir, network, r, world, floor_residuals);
    std::cout << fmt::format("wrote {}\n", o.common.out);
    return kOk;
}

int RunRefine(const RefineCmd& o) {
    RefuseOverwrite(o.out, o.overwrite);
    if (!(o.step >= 1)) PERCEPT_THROW("--step must be at least 1, not {}", o.step);
    io::RecordingReaderOptions ro;
    ro.load_color = false;
    ro.load_ir = false;
    ro.skip_unreadable = true;
    io::RecordingReader reader(o.recording, ro);
    const NetworkInfo network = o.network.empty() ? reader.network() : io::ReadNetworkYaml(o.network);
    // One people detector per camera with depth, its floor estimated (not taken from the
    // calibration being checked) with the calibrated height as the prior.
    for (const auto& c : network.cameras) {
        if (!(c.mount != Mount::kFixed || reader.network().Find(c.id))) PERCEPT_THROW("camera '{}' of {} is not in the recording",
                       c.id, o.network);
    }
    FloorCollector collector(network);
    if (!(collector.cameras() >= 2)) PERCEPT_THROW("refinement needs two or more fixed depth cameras; {} has {}", o.recording,
                   collector.cameras());
    std::map<std::string, std::int64_t> count;
    std::vector<PersonSighting> sightings;
    std::size_t frames = 0, several = 0;
    while (auto frame = reader.Next()) {
        if (!collector.Has(frame->camera_id) || count[frame->camera_id]++ % o.step != 0) continue;
        const auto r = collector.Add(*frame);
        if (!r) continue;
        if (r->people.size() == 1) {
            sightings.push_back({frame->camera_id, frame->stamp_ns, r->people.front().top_cam});
        } else if (r->people.size() > 1) {
            ++several;
        }
        if (!o.quiet && ++frames % 100 == 0) std::cerr << fmt::format("calibrate: {} frames\r", frames);
    }
    if (!o.quiet && frames >= 100) std::cerr << '\n';
    const std::map<std::string, detect::Plane> floors = o.no_floor ? std::map<std::string, detect::Plane>{} : collector.Floors();
    RefinementOptions options;
    options.reference = o.reference;
    options.near_side_m = o.near_side_m;
    const RefinementResult r = RefineFromPeople(network, sightings, floors, options);
    std::cout << fmt::format("refinement: {} sightings of one person ({} frames with several people skipped); "
                             "disagreement {:.0f} -> {:.0f} mm RMS; near-side offset {:.0f} mm\n",
                             sightings.size(), several, r.before_mm, r.after_mm, r.offset_m * 1000);
    for (const auto& c : r.cameras) {
        std::string floor = floors.count(c.id) ? fmt::format("floor {:.2f} deg, {:+.0f} mm{}", c.floor_tilt_deg, c.floor_height_mm,
                                                              c.floor_applied ? "" : " (not applied)")
                                               : std::string("no floor");
        std::string plane = c.applied ? fmt::format("moved {:+.0f} {:+.0f} mm, {:+.2f} deg", c.dx_mm, c.dy_mm, c.dyaw_deg)
                                      : "kept: " + c.why_not;
        std::cout << fmt::format("  {:<8} {:>5} matches  {:.0f} -> {:.0f} mm  {}; {}\n", c.id, c.matches, c.before_mm,
                                 c.after_mm, floor, plane);
    }
    r.network.Validate();
    io::WriteNetworkYaml(o.out, r.network);
    std::cout << fmt::format("wrote {}\n", o.out);
    return kOk;
}

int RunSimulate(const SimulateCmd& o) {
    const BoardSpec board = ParseBoardSpec(o.board);
    if (!(o.placements >= 2 && o.placements <= 2000)) PERCEPT_THROW("--placements must be 2..2000, not {}", o.placements);
    sim::Simulator simulator(sim::LoadScenario(FindScenario(o.scenario)));
    const NetworkInfo& network = simulator.network();
    // Placements in the world: for the network (in view of pairs of cameras), or for one
    // camera's intrinsics (--sweep: poses in front of it, only its frames written).
    std::vector<BoardPlacement> placements;
    const CameraInfo* swept = nullptr;
    if (!o.sweep.empty()) {
        swept = network.Find(o.sweep);
        if (!swept) PERCEPT_THROW("--sweep {}: scenario '{}' has no such camera", o.sweep, o.scenario);
        for (const Isometry3d& T : SweepBoard(BoardImager(*swept), board, o.placements, o.seed)) {
            placements.push_back({BoardImagerPose(*swept) * T, false});
        }
    } else {
        placements = PlaceBoards(network, board, o.placements, o.seed);
    }
    io::RecordingWriterOptions wo;
    wo.overwrite = o.overwrite;
    io::RecordingWriter writer(o.out, network, wo);
    if (o.stream != "color" && o.stream != "ir") PERCEPT_THROW("--stream must be color or ir, not '{}'", o.stream);
    Rng rng(SubSeed(o.seed, 0xCA11B));
    std::size_t seen = 0;
    for (std::size_t p = 0; p < placements.size(); ++p) {
        for (const auto& cam : network.cameras) {
            if (cam.mount != Mount::kFixed || (swept && cam.id != swept->id)) continue;
            const bool ir = o.stream == "ir" || !(cam.has_color && cam.color);
            if (ir && !(cam.has_ir && cam.depth)) continue;  // neither colour nor IR: no image to show
            const Intrinsics& k = ir ? *cam.depth : *cam.color;
            const Isometry3d T_world_imager = ir ? cam.T_world_cam : cam.T_world_cam * cam.T_cam_color;
            const Isometry3d T = T_world_imager.inverse() * placements[p].T_world_board;
            Frame f;
            f.camera = std::make_shared<CameraInfo>(cam);
            f.camera_id = cam.id;
            f.stamp_ns = static_cast<Stamp>(p) * 1'000'000'000LL;
            f.index = static_cast<std::int64_t>(p);
            f.T_world_cam = cam.T_world_cam;
            const auto gray = RenderBoardView(board, k, T, rng);
            seen += BoardVisible(board, k, T) ? 1 : 0;
            if (!ir) {
                f.color = ColorImage(gray.width(), gray.height(), 3);
                for (std::size_t i = 0; i < gray.size(); ++i) {
                    for (int c = 0; c < 3; ++c) f.color.data()[i * 3 + static_cast<std::size_t>(c)] = gray.data()[i];
                }
            } else {
                f.ir = IrImage(gray.width(), gray.height(), 1);
                for (std::size_t i = 0; i < gray.size(); ++i) f.ir.data()[i] = static_cast<std::uint16_t>(gray.data()[i] * 16);
            }
            if (cam.has_depth && cam.depth) {
                f.depth = RenderBoardDepth(board, *cam.depth, ir ? T : cam.T_cam_color * T);
                AddFloorDepth(*cam.depth, cam.T_world_cam, f.depth);
            }
            writer.Write(f);
        }
    }
    writer.Close();
    if (swept) {
        std::cout << fmt::format("wrote {}: {} views of {} by {} of '{}', one per second; network.yaml holds the true "
                                 "intrinsics and poses\n",
                                 o.out, placements.size(), board.ToString(), swept->id, o.scenario);
    } else {
        std::cout << fmt::format("wrote {}: {} board placements ({}) in view of the {} cameras of '{}' ({} views in full; "
                                 "the first lies on the floor, at 0 s), one per second; network.yaml holds the true poses\n",
                                 o.out, placements.size(), board.ToString(), network.cameras.size(), o.scenario, seen);
    }
    return kOk;
}

void AddCommon(CLI::App* cmd, Common& c) {
    cmd->add_option("--recording", c.recording, "recording folder with the board's views (or --images)");
    cmd->add_option("--board", c.board, kBoardHelp)->required();
    cmd->add_option("--out", c.out, "network.yaml to write")->required();
    cmd->add_option("--stream", c.stream, "image to find the board in: auto (colour, else IR), color or ir")->capture_default_str();
    cmd->add_option("--step", c.step, "search every N-th frame of each camera")->capture_default_str();
    cmd->add_option("--report-dir", c.report_dir, "folder for the report's pictures (and report.json)");
    cmd->add_flag("--overwrite", c.overwrite, "replace an existing --out");
    cmd->add_flag("--no-sector-retry", c.no_sector_retry, "chessboards: no second search with OpenCV's sector-based "
                                                          "detector (frames without a board 5 ms instead of 60 ms at "
                                                          "640x480; small or steep boards may be missed)");
    cmd->add_flag("--quiet", c.quiet, "no progress on stderr");
}

}  // namespace

void AddCalibrateCommand(CLI::App& app, Runner& run) {
    CLI::App* cmd = app.add_subcommand("calibrate", "Calibrate the camera network from recordings of a board "
                                                    "(docs/calibration.md).");
    cmd->require_subcommand(1);

    auto b = std::make_shared<BoardOptions>();
    CLI::App* board = cmd->add_subcommand("board", "Write a board to print (.pdf at its exact size, or .png at 300 dpi).");
    board->add_option("--board", b->board, kBoardHelp)->required();
    board->add_option("--out", b->out, "board.pdf or board.png")->required();
    board->add_flag("--overwrite", b->overwrite, "replace an existing --out");
    board->callback([&run, b] { run = [b] { return RunBoard(*b); }; });

    auto i = std::make_shared<IntrinsicsCmd>();
    CLI::App* intr = cmd->add_subcommand("intrinsics", "One camera's intrinsics and lens distortion from a recording of "
                                                       "the board moved through its view; writes network.yaml with them.");
    AddCommon(intr, i->common);
    intr->add_option("--camera", i->camera, "the camera to calibrate (with --images: its name in the network.yaml written)")->required();
    intr->add_option("--images", i->common.images, "instead of --recording: the camera's photos of the board, e.g. "
                                                   "'photos/left*.jpg' (wildcards in the file name)")->expected(1);
    intr->add_option("--model", i->model, "distortion model: plumb_bob, rational or none")->capture_default_str();
    intr->add_option("--max-views", i->max_views, "views chosen for the solve (coverage, tilt)")->capture_default_str();
    intr->callback([&run, i] { run = [i] { return RunIntrinsics(*i); }; });

    auto n = std::make_shared<NetworkCmd>();
    CLI::App* net = cmd->add_subcommand("network", "Every fixed camera's pose from a recording of the board held where "
                                                   "two or more cameras see it; writes network.yaml.");
    AddCommon(net, n->common);
    net->add_option("--images", n->common.images, "instead of --recording, one per camera: ID=PATTERN, e.g. "
                                                  "left=photos/left*.jpg; the i-th file of every camera is one board "
                                                  "placement; intrinsics are calibrated from the same photos");
    net->add_option("--reference", n->reference, "the camera the solve starts from (default: the first)");
    net->add_option("--floor-at", n->floor_at_s, "seconds into the recording when the board lay face up on the floor: "
                                                 "it sets the world frame (z up, floor z = 0)");
    net->add_option("--floor-x", n->floor_x, "with --floor-at: the world's x along the board's columns, rows, "
                                             "-columns or -rows")->capture_default_str();
    net->add_flag("--floor-from-depth", n->floor_from_depth, "set the world frame from the floor the cameras' depth sees "
                                                            "(z up, floor z = 0, x along the reference camera's view)");
    net->add_option("--sync-ms", n->sync_ms, "views of different cameras this close in time are one placement")->capture_default_str();
    net->add_option("--max-view-rms", n->max_view_rms_px, "views worse than this (px) after the solve are dropped")->capture_default_str();
    net->add_option("--size-tolerance", n->size_tolerance, "largest relative difference between the board's size and "
                                                           "what depth measures")->capture_default_str();
    net->add_option("--compare-to", n->compare_to, "another network.yaml: print each camera's difference to it "
                                                   "(relative to the reference camera)");
    net->callback([&run, n] { run = [n] { return RunNetwork(*n); }; });

    auto f = std::make_shared<RefineCmd>();
    CLI::App* refine = cmd->add_subcommand("refine", "Refine a calibrated network from a recording of one person walking "
                                                     "through it: each camera's floor, then the tracks made to agree.");
    refine->add_option("--recording", f->recording, "recording of one person walking (depth)")->required();
    refine->add_option("--network", f->network, "the calibration to refine (default: the recording's network.yaml)");
    refine->add_option("--out", f->out, "network.yaml to write")->required();
    refine->add_option("--reference", f->reference, "the camera kept in place (default: the first)");
    refine->add_option("--step", f->step, "use every N-th frame of each camera")->capture_default_str();
    refine->add_option("--near-side", f->near_side_m, "how far (m) the top of a head seen by a camera lies short of "
                                                      "the person's axis along the line of sight")->capture_default_str();
    refine->add_flag("--no-floor", f->no_floor, "keep every camera's tilt and height (no floor from depth)");
    refine->add_flag("--overwrite", f->overwrite, "replace an existing --out");
    refine->add_flag("--quiet", f->quiet, "no progress on stderr");
    refine->callback([&run, f] { run = [f] { return RunRefine(*f); }; });

    auto s = std::make_shared<SimulateCmd>();
    CLI::App* simc = cmd->add_subcommand("simulate", "Write a recording of a board held in view of a simulated "
                                                     "network's cameras (to try or test the calibration).");
    simc->add_option("--scenario", s->scenario, "scenario name or YAML file")->capture_default_str();
    simc->add_option("--board", s->board, kBoardHelp)->capture_default_str();
    simc->add_option("--placements", s->placements, "board placements (the first on the floor)")->capture_default_str();
    simc->add_option("--seed", s->seed, "random seed")->capture_default_str();
    simc->add_option("--stream", s->stream, "the image the board is drawn in: color (IR for cameras without colour) "
                                            "or ir")->capture_default_str();
    simc->add_option("--sweep", s->sweep, "views for one camera's intrinsics instead: the board moved through this "
                                          "camera's view, tilted up to 45 degrees");
    simc->add_option("--out", s->out, "recording folder to write")->required();
    simc->add_flag("--overwrite", s->overwrite, "replace a recording already in --out");
    simc->callback([&run, s] { run = [s] { return RunSimulate(*s); }; });
}

}  // namespace percept::apps
