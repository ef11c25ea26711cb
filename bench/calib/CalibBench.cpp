// Board corner detection at 640x480 against OpenCV's findChessboardCorners with its defaults,
// and the network solve for 8 cameras and 200 board placements (sparse against dense Schur).
#include "percept/calib/BoardSimulation.hpp"
#include "percept/calib/Detection.hpp"
#include "percept/calib/NetworkCalibration.hpp"
#include "percept/io/ImageIo.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>

namespace {

using namespace percept;
using namespace percept::calib;
namespace fs = std::filesystem;

const BoardSpec kPhotosBoard = ParseBoardSpec("chessboard:9x6:0.025");
const Intrinsics kVga(640, 480, 525, 525, 319.5, 239.5);

// OpenCV's stereo photos when fetched (scripts/fetch-calib-images.sh); else none.
std::vector<Image<std::uint8_t>> Photos() {
    std::vector<Image<std::uint8_t>> out;
    const fs::path dir = fs::path(PERCEPT_SOURCE_DIR) / "models" / "opencv-doc";
    for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
        for (const char* side : {"left", "right"}) {
            const fs::path p = dir / fmt::format("{}{:02d}.jpg", side, i);
            if (fs::exists(p)) out.push_back(io::ReadImage8(p));
        }
    }
    return out;
}

// Rendered 640x480 frames: 0 holds the board (8x5, tilted up to 40 degrees), 1 holds none.
std::vector<Image<std::uint8_t>> Rendered(bool with_board) {
    const BoardSpec board = ParseBoardSpec("chessboard:9x6:0.03");
    Rng rng(5);
    std::vector<Image<std::uint8_t>> out;
    while (out.size() < 12) {
        Isometry3d T = Isometry3d::Identity();
        T.linear() = (Eigen::AngleAxisd(rng.Uniform(-0.7, 0.7), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(rng.Uniform(-0.7, 0.7), Eigen::Vector3d::UnitX())).toRotationMatrix();
        T.translation() = Eigen::Vector3d(rng.Uniform(-0.15, 0.15), rng.Uniform(-0.1, 0.1), rng.Uniform(0.6, 1.3)) -
                          T.linear() * Eigen::Vector3d(board.WidthM() / 2, board.HeightM() / 2, 0);
        if (with_board && !BoardVisible(board, kVga, T)) continue;
        if (!with_board) T.translation().z() = -5;  // behind the camera: background only
        out.push_back(RenderBoardView(board, kVga, T, rng));
    }
    return out;
}

const std::vector<Image<std::uint8_t>>& Set(int which) {
    static const std::vector<Image<std::uint8_t>> photos = Photos(), board = Rendered(true), empty = Rendered(false);
    return which == 0 ? photos : which == 1 ? board : empty;
}

const BoardSpec& SetBoard(int which) {
    static const BoardSpec rendered = ParseBoardSpec("chessboard:9x6:0.03");
    return which == 0 ? kPhotosBoard : rendered;
}

const char* SetName(int which) { return which == 0 ? "opencv_photos" : which == 1 ? "rendered_board" : "no_board"; }

void BM_DetectPercept(benchmark::State& state) {
    const auto& images = Set(static_cast<int>(state.range(0)));
    if (images.empty()) return state.SkipWithError("OpenCV's photos not fetched: run scripts/fetch-calib-images.sh");
    cv::setNumThreads(1);
    DetectorOptions options;
    options.sector_retry = state.range(1) == 1;
    const BoardDetector detector(SetBoard(static_cast<int>(state.range(0))), options);
    std::size_t i = 0, found = 0;
    for (auto _ : state) {
        const auto d = detector.Detect(images[i++ % images.size()].View());
        found += d.empty() ? 0 : 1;
        benchmark::DoNotOptimize(d);
    }
    state.SetLabel(fmt::format("{}{}, found {:.0f}%", SetName(static_cast<int>(state.range(0))),
                               options.sector_retry ? "" : ", no sector retry",
                               100.0 * static_cast<double>(found) / static_cast<double>(state.iterations())));
}
BENCHMARK(BM_DetectPercept)->ArgsProduct({{0, 1, 2}, {1, 0}})->Unit(benchmark::kMillisecond);

// The baseline: cv::findChessboardCorners(image, size, corners) with its default flags
// (adaptive threshold, normalized image), then OpenCV's sample cornerSubPix (11x11).
void BM_DetectOpenCvDefaults(benchmark::State& state) {
    const auto& images = Set(static_cast<int>(state.range(0)));
    if (images.empty()) return state.SkipWithError("OpenCV's photos not fetched: run scripts/fetch-calib-images.sh");
    cv::setNumThreads(1);
    const BoardSpec& board = SetBoard(static_cast<int>(state.range(0)));
    const cv::Size pattern(board.InnerCornersX(), board.InnerCornersY());
    std::size_t i = 0, found = 0;
    for (auto _ : state) {
        const auto& img = images[i++ % images.size()];
        const cv::Mat m(img.height(), img.width(), CV_8UC1, const_cast<std::uint8_t*>(img.data()));
        std::vector<cv::Point2f> corners;
        if (cv::findChessboardCorners(m, pattern, corners)) {
            cv::cornerSubPix(m, corners, cv::Size(11, 11), cv::Size(-1, -1),
                             cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
            ++found;
        }
        benchmark::DoNotOptimize(corners);
    }
    state.SetLabel(fmt::format("{}, found {:.0f}%", SetName(static_cast<int>(state.range(0))),
                               100.0 * static_cast<double>(found) / static_cast<double>(state.iterations())));
}
BENCHMARK(BM_DetectOpenCvDefaults)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// 8 cameras on a 5 m circle, 2.6 m high, looking at the centre; 200 placements; corners
// projected with 0.2 px noise.
struct Problem {
    std::vector<CameraToCalibrate> cameras;
    std::vector<BoardView> views;
    BoardSpec board = ParseBoardSpec("chessboard:8x5:0.12");
};

const Problem& EightCameras() {
    static const Problem problem = [] {
        Problem p;
        NetworkInfo network;
        for (int c = 0; c < 8; ++c) {
            CameraInfo cam;
            cam.id = fmt::format("cam{}", c);
            cam.has_depth = false;
            cam.color = kVga;
            const double a = c * M_PI / 4;
            const Eigen::Vector3d pos(5 * std::cos(a), 5 * std::sin(a), 2.6), target(0, 0, 1.0);
            const Eigen::Vector3d z = (target - pos).normalized();
            const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized(), y = z.cross(x);
            cam.T_world_cam.linear() << x, y, z;
            cam.T_world_cam.translation() = pos;
            network.cameras.push_back(cam);
            p.cameras.push_back({cam.id, kVga});
        }
        const auto placements = PlaceBoards(network, p.board, 200, 3);
        Rng rng(9);
        for (std::size_t k = 0; k < placements.size(); ++k) {
            for (const auto& cam : network.cameras) {
                const Isometry3d T = cam.T_world_cam.inverse() * placements[k].T_world_board;
                if (!BoardVisible(p.board, kVga, T)) continue;
                BoardView v{cam.id, static_cast<std::int64_t>(k), {}};
                for (int id = 0; id < p.board.CornerCount(); ++id) {
                    v.detection.ids.push_back(id);
                    v.detection.pixels.push_back(kVga.Project(T * p.board.Corner(id)) +
                                                 Eigen::Vector2d(rng.Gaussian(0, 0.2), rng.Gaussian(0, 0.2)));
                }
                p.views.push_back(std::move(v));
            }
        }
        return p;
    }();
    return problem;
}

void BM_NetworkSolve(benchmark::State& state) {
    const Problem& p = EightCameras();
    NetworkOptions options;
    options.sparse = state.range(0) == 1;
    options.covariance = state.range(1) == 1;
    double rms = 0;
    for (auto _ : state) {
        const NetworkResult r = CalibrateNetwork(p.board, p.cameras, p.views, options);
        rms = r.rms_px;
        benchmark::DoNotOptimize(r);
    }
    state.SetLabel(fmt::format("{} Schur{}, {} views, RMS {:.3f} px", options.sparse ? "sparse" : "dense",
                               options.covariance ? " + covariance" : "", p.views.size(), rms));
}
BENCHMARK(BM_NetworkSolve)->Args({1, 0})->Args({0, 0})->Args({1, 1})->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
