#include "percept/calib/Detection.hpp"

#include "percept/calib/internal/Aruco.hpp"
#include "percept/cloud/DepthFilter.hpp"
#include "percept/core/Error.hpp"

#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace percept::calib {

struct BoardDetector::Impl {
    cv::Ptr<cv::aruco::Dictionary> dictionary;
    cv::Ptr<cv::aruco::CharucoBoard> charuco;
    cv::Ptr<cv::aruco::DetectorParameters> parameters;
};

namespace {

cv::Mat Wrap(ImageView<const std::uint8_t> gray) {
    return cv::Mat(gray.height(), gray.width(), CV_8UC1, const_cast<std::uint8_t*>(gray.data()),
                   static_cast<std::size_t>(gray.stride()));
}

// Mean grey level inside the quadrilateral of four corners (sampled at its centre and four
// points half-way to the corners).
double QuadMean(const cv::Mat& gray, const cv::Point2f& a, const cv::Point2f& b, const cv::Point2f& c,
                const cv::Point2f& d) {
    const cv::Point2f centre = (a + b + c + d) * 0.25f;
    double sum = 0;
    int n = 0;
    for (const cv::Point2f& p : {centre, (centre + a) * 0.5f, (centre + b) * 0.5f, (centre + c) * 0.5f,
                                 (centre + d) * 0.5f}) {
        const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
        if (x < 0 || y < 0 || x >= gray.cols || y >= gray.rows) continue;
        sum += gray.at<std::uint8_t>(y, x);
        ++n;
    }
    return n > 0 ? sum / n : 128.0;
}

// OpenCV returns nx corners per row but may start at any of the four outer corners. Fix the
// handedness from the image (board x then y turn clockwise on screen, as seen from the front)
// and the 180-degree turn from the squares' colours: board square (1, 1), between corners
// 0, 1, nx, nx + 1, is black.
void FixChessboardOrder(const cv::Mat& gray, int nx, int ny, bool unique, std::vector<cv::Point2f>& corners) {
    auto at = [&](int c, int r) -> cv::Point2f& { return corners[static_cast<std::size_t>(r * nx + c)]; };
    const cv::Point2f ex = at(1, 0) - at(0, 0), ey = at(0, 1) - at(0, 0);
    if (ex.x * ey.y - ex.y * ey.x < 0) {
        for (int r = 0; r < ny; ++r) std::reverse(corners.begin() + r * nx, corners.begin() + (r + 1) * nx);
    }
    if (!unique) return;
    // Squares of the first inner row alternate black, white, ...: their contrast says which.
    double score = 0;
    for (int c = 0; c + 1 < nx; ++c) {
        const double mean = QuadMean(gray, at(c, 0), at(c + 1, 0), at(c + 1, 1), at(c, 1));
        score += (c % 2 == 0 ? 1.0 : -1.0) * mean;
    }
    if (score > 0) std::reverse(corners.begin(), corners.end());  // the "black" squares are light
}

float SubPixWindow(const std::vector<cv::Point2f>& corners, int nx) {
    float spacing = 1e9f;
    for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
        if (static_cast<int>(i % nx) == nx - 1) continue;
        spacing = std::min(spacing, static_cast<float>(cv::norm(corners[i + 1] - corners[i])));
    }
    return std::clamp(spacing * 0.4f, 2.0f, 11.0f);
}

}  // namespace

BoardDetector::BoardDetector(BoardSpec board, DetectorOptions options)
    : board_(std::move(board)), options_(options), impl_(std::make_unique<Impl>()) {
    board_.Validate();
    if (board_.type == BoardType::kCharuco) {
        impl_->dictionary = internal::MakeDictionary(board_.dictionary);
        impl_->charuco = internal::MakeCharuco(board_);
        impl_->parameters = cv::aruco::DetectorParameters::create();
        impl_->parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE;
    }
}

BoardDetector::~BoardDetector() = default;
BoardDetector::BoardDetector(BoardDetector&&) noexcept = default;
BoardDetector& BoardDetector::operator=(BoardDetector&&) noexcept = default;

BoardDetection BoardDetector::Detect(ImageView<const std::uint8_t> gray_view) const {
    PERCEPT_ENSURE(gray_view.channels() == 1, "board detection needs a grey image, got {} channels",
                   gray_view.channels());
    BoardDetection out;
    if (gray_view.empty()) {
        out.reason = "empty image";
        return out;
    }
    const cv::Mat gray = Wrap(gray_view);
    if (board_.type == BoardType::kChessboard) {
        const int nx = board_.InnerCornersX(), ny = board_.InnerCornersY();
        const cv::Size pattern(nx, ny);
        double scale = 1.0;
        cv::Mat search = gray;
        if (options_.search_width > 0 && gray.cols > options_.search_width) {
            scale = static_cast<double>(options_.search_width) / gray.cols;
            cv::resize(gray, search, cv::Size(), scale, scale, cv::INTER_AREA);
        }
        int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
        if (options_.fast_check) flags |= cv::CALIB_CB_FAST_CHECK;
        std::vector<cv::Point2f> corners;
        bool found = cv::findChessboardCorners(search, pattern, corners, flags);
        if (!found && options_.sector_retry) {
            // Boards the quadrilateral search misses (squares of about 10 px, steep tilts):
            // OpenCV's sector-based detector, slower (30-50 ms at 640x480) but more robust.
            found = cv::findChessboardCornersSB(search, pattern, corners, cv::CALIB_CB_NORMALIZE_IMAGE);
        }
        if (!found || static_cast<int>(corners.size()) != nx * ny) {
            out.reason = "no chessboard of " + std::to_string(nx) + "x" + std::to_string(ny) + " inner corners";
            return out;
        }
        if (scale != 1.0) {
            for (auto& p : corners) p = cv::Point2f(static_cast<float>((p.x + 0.5) / scale - 0.5),
                                                    static_cast<float>((p.y + 0.5) / scale - 0.5));
        }
        const float win = SubPixWindow(corners, nx);
        cv::cornerSubPix(gray, corners, cv::Size(static_cast<int>(win), static_cast<int>(win)), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
        FixChessboardOrder(gray, nx, ny, board_.OrientationUnique(), corners);
        out.ids.resize(corners.size());
        std::iota(out.ids.begin(), out.ids.end(), 0);
        out.pixels.reserve(corners.size());
        for (const auto& p : corners) out.pixels.emplace_back(p.x, p.y);
        return out;
    }

    auto find = [&](const cv::Mat& image, std::vector<int>& ids, std::vector<cv::Point2f>& corners) {
        std::vector<int> marker_ids;
        std::vector<std::vector<cv::Point2f>> marker_corners;
        cv::aruco::detectMarkers(image, impl_->dictionary, marker_corners, marker_ids, impl_->parameters);
        if (marker_ids.empty()) return 0;
        cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, image, impl_->charuco, corners, ids);
        return static_cast<int>(marker_ids.size());
    };
    std::vector<int> ids;
    std::vector<cv::Point2f> corners;
    const int markers = find(gray, ids, corners);
    if (static_cast<int>(ids.size()) < options_.min_charuco_corners) {
        cv::Mat mirrored;
        cv::flip(gray, mirrored, 1);
        std::vector<int> mirror_ids;
        std::vector<cv::Point2f> mirror_corners;
        find(mirrored, mirror_ids, mirror_corners);
        if (static_cast<int>(mirror_ids.size()) >= options_.min_charuco_corners) {
            out.reason = "the ChArUco board is mirrored (printed mirrored, or seen from behind)";
        } else {
            out.reason = "no ChArUco board (" + std::to_string(markers) + " markers, " +
                         std::to_string(ids.size()) + " corners; need " +
                         std::to_string(options_.min_charuco_corners) + ")";
        }
        return out;
    }
    // OpenCV 4.6 leaves the interpolated corners half a pixel off on sharp images; refine them
    // here, with a window that stays inside the white gap between a corner and the markers.
    float spacing = 1e9f;
    for (std::size_t i = 0; i < corners.size(); ++i) {
        for (std::size_t j = i + 1; j < corners.size(); ++j) {
            spacing = std::min(spacing, static_cast<float>(cv::norm(corners[i] - corners[j])));
        }
    }
    const double gap = (board_.square_m - board_.marker_m) / (2.0 * board_.square_m);
    const int win = std::clamp(static_cast<int>(0.8 * gap * spacing), 2, 11);
    cv::cornerSubPix(gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
    std::vector<std::size_t> order(ids.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
    for (std::size_t i : order) {
        out.ids.push_back(ids[i]);
        out.pixels.emplace_back(corners[i].x, corners[i].y);
    }
    return out;
}

Image<std::uint8_t> ToGray(const ColorImage& rgb) {
    PERCEPT_ENSURE(rgb.channels() == 3, "expected an RGB image, got {} channels", rgb.channels());
    Image<std::uint8_t> out(rgb.width(), rgb.height(), 1);
    const cv::Mat in(rgb.height(), rgb.width(), CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
    cv::Mat dst(out.height(), out.width(), CV_8UC1, out.data());
    cv::cvtColor(in, dst, cv::COLOR_RGB2GRAY);
    return out;
}

Image<std::uint8_t> IrToGray(const IrImage& ir) {
    Image<std::uint8_t> out;
    cloud::RescaleIr(ir, 1.0, 99.0, out);
    return out;
}

}  // namespace percept::calib
