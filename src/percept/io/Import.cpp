// Several cameras' image folders and videos into one recording.
#include "percept/io/Import.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/ImageIo.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>

namespace percept::io {
namespace fs = std::filesystem;
namespace {

std::string Lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool HasImageExtension(const fs::path& file) {
    static const char* kExtensions[] = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm"};
    const std::string ext = Lower(file.extension().string());
    return std::any_of(std::begin(kExtensions), std::end(kExtensions), [&](const char* x) { return ext == x; });
}

}  // namespace

std::vector<fs::path> ImageFilesIn(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && HasImageExtension(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

struct ColorFrames::Impl {
    fs::path path;
    std::vector<fs::path> files;
    std::size_t next = 0;
    cv::VideoCapture video;
};

ColorFrames::ColorFrames(const fs::path& path) : impl_(std::make_unique<Impl>()) {
    impl_->path = path;
    if (fs::is_directory(path)) {
        impl_->files = ImageFilesIn(path);
        if (impl_->files.empty()) PERCEPT_THROW("{}: no images (png, jpg, bmp, tif, ppm) in the folder", path.string());
    } else if (fs::is_regular_file(path) && HasImageExtension(path)) {
        impl_->files = {path};  // one photo
    } else if (fs::is_regular_file(path)) {
        if (!impl_->video.open(path.string()) || !impl_->video.isOpened())
            PERCEPT_THROW("{}: OpenCV cannot open it as a video", path.string());
    } else {
        PERCEPT_THROW("{}: no such folder or video", path.string());
    }
}

ColorFrames::~ColorFrames() = default;
ColorFrames::ColorFrames(ColorFrames&&) noexcept = default;
ColorFrames& ColorFrames::operator=(ColorFrames&&) noexcept = default;

bool ColorFrames::is_video() const { return impl_->files.empty(); }
std::size_t ColorFrames::count_hint() const { return impl_->files.size(); }
std::size_t ColorFrames::position() const { return impl_->next; }

std::optional<ColorImage> ColorFrames::Next(const ExpectedSize& size) {
    Impl& m = *impl_;
    if (!is_video()) {
        if (m.next >= m.files.size()) return std::nullopt;
        return ReadColor(m.files[m.next++], size);
    }
    cv::Mat bgr;
    if (!m.video.read(bgr) || bgr.empty()) return std::nullopt;
    ++m.next;
    if (bgr.depth() != CV_8U || (bgr.channels() != 3 && bgr.channels() != 1))
        PERCEPT_THROW("{}: frame {} is not 8-bit color", m.path.string(), m.next - 1);
    if ((size.width > 0 && bgr.cols != size.width) || (size.height > 0 && bgr.rows != size.height))
        PERCEPT_THROW("{}: frame {} is {}x{}, the calibration says {}x{}", m.path.string(), m.next - 1, bgr.cols,
                      bgr.rows, size.width, size.height);
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, bgr.channels() == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_BGR2RGB);
    ColorImage out(rgb.cols, rgb.rows, 3);
    for (int y = 0; y < rgb.rows; ++y) std::memcpy(out.Row(y), rgb.ptr(y), static_cast<std::size_t>(rgb.cols) * 3);
    return out;
}

CameraImportSummary ImportCameras(const NetworkInfo& calibration, const std::vector<CameraImages>& images,
                                  const fs::path& out, const CameraImportOptions& options) {
    PERCEPT_ENSURE(!images.empty(), "no camera images to import");
    PERCEPT_ENSURE(std::isfinite(options.rate_hz) && options.rate_hz >= 0,
                   "the frame rate must be positive (or 0: the network's), not {}", options.rate_hz);
    calibration.Validate();
    CameraImportSummary summary;
    summary.network.name = calibration.name.empty() ? out.filename().string() : calibration.name;
    std::map<std::string, const CameraImages*> by_id;
    for (const CameraImages& ci : images) {
        if (!by_id.emplace(ci.camera_id, &ci).second) PERCEPT_THROW("camera '{}' is given images twice", ci.camera_id);
        if (ci.color.empty() && ci.depth.empty()) PERCEPT_THROW("camera '{}': neither color nor depth given", ci.camera_id);
        const auto it = std::find_if(calibration.cameras.begin(), calibration.cameras.end(),
                                     [&](const CameraInfo& c) { return c.id == ci.camera_id; });
        if (it == calibration.cameras.end()) PERCEPT_THROW("camera '{}' is not in the calibration", ci.camera_id);
    }
    for (const CameraInfo& c : calibration.cameras) {
        const auto it = by_id.find(c.id);
        if (it == by_id.end()) {
            summary.not_imported.push_back(c.id);
            continue;
        }
        CameraInfo cam = c;
        cam.has_color = !it->second->color.empty();
        cam.has_depth = !it->second->depth.empty();
        cam.has_ir = false;
        if (cam.has_color && !cam.color) PERCEPT_THROW("camera '{}': color images but no color intrinsics", c.id);
        if (cam.has_depth && !cam.depth) PERCEPT_THROW("camera '{}': depth images but no depth intrinsics", c.id);
        if (!cam.has_depth) cam.depth.reset();
        if (!cam.has_color) cam.color.reset();
        if (options.rate_hz > 0) cam.rate_hz = options.rate_hz;
        summary.network.cameras.push_back(std::move(cam));
    }
    summary.network.Validate();

    RecordingWriter writer(out, summary.network, options.writer);
    for (const CameraInfo& cam : summary.network.cameras) {
        const CameraImages& ci = *by_id.at(cam.id);
        std::optional<ColorFrames> color;
        if (cam.has_color) color.emplace(ci.color);
        std::vector<fs::path> depth_files;
        if (cam.has_depth) {
            if (!fs::is_directory(ci.depth)) PERCEPT_THROW("camera '{}': {} is not a folder", cam.id, ci.depth.string());
            depth_files = ImageFilesIn(ci.depth);
            if (depth_files.empty()) PERCEPT_THROW("camera '{}': no depth images in {}", cam.id, ci.depth.string());
            if (color && !color->is_video() && color->count_hint() != depth_files.size())
                PERCEPT_THROW("camera '{}': {} color images but {} depth images", cam.id, color->count_hint(),
                              depth_files.size());
        }
        std::size_t n = 0;
        for (;; ++n) {
            if (options.max_frames && n >= options.max_frames) break;
            Frame f;
            f.camera_id = cam.id;
            f.index = static_cast<std::int64_t>(n);
            const double offset_ns = double(n) * 1e9 / cam.rate_hz;
            f.T_world_cam = cam.T_world_cam;
            if (color) {
                auto img = color->Next({cam.color->width(), cam.color->height()});
                if (!img) {
                    if (cam.has_depth && n < depth_files.size())
                        PERCEPT_THROW("camera '{}': the video {} ends after {} frames, {} depth images", cam.id,
                                      ci.color.string(), n, depth_files.size());
                    break;
                }
                f.color = std::move(*img);
            }
            if (cam.has_depth) {
                if (n >= depth_files.size()) {
                    if (color && color->is_video())
                        PERCEPT_THROW("camera '{}': the video {} has more frames than the {} depth images", cam.id,
                                      ci.color.string(), depth_files.size());
                    break;
                }
                f.depth = ReadImage16(depth_files[n], {cam.depth->width(), cam.depth->height()});
            }
            // first + i / rate, exact in integers, or an error where it leaves the int64 range.
            if (!(std::abs(offset_ns) < 9.2e18) ||
                __builtin_add_overflow(options.first_stamp_ns, static_cast<Stamp>(std::llround(offset_ns)), &f.stamp_ns))
                PERCEPT_THROW("camera '{}': frame {} would be stamped outside the 64-bit nanosecond range", cam.id, n);
            writer.Write(f);
        }
        if (n == 0) PERCEPT_THROW("camera '{}': no frames read from {}", cam.id, (cam.has_color ? ci.color : ci.depth).string());
        summary.frames.push_back(n);
    }
    writer.Close();
    return summary;
}

}  // namespace percept::io
