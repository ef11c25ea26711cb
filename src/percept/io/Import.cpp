// Several cameras' image folders and videos into one recording.
#include "percept/io/Import.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/ImageIo.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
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

bool ParseStampUnit(const std::string& text, StampUnit& out) {
    if (text == "s") out = StampUnit::kSeconds;
    else if (text == "ms") out = StampUnit::kMilliseconds;
    else if (text == "us") out = StampUnit::kMicroseconds;
    else if (text == "ns") out = StampUnit::kNanoseconds;
    else return false;
    return true;
}

std::vector<Stamp> ReadStampFile(const fs::path& file, StampUnit unit) {
    std::ifstream in(file);
    if (!in) PERCEPT_THROW("cannot read the stamp file {}", file.string());
    const std::int64_t ns_per_unit = unit == StampUnit::kSeconds        ? 1'000'000'000
                                     : unit == StampUnit::kMilliseconds ? 1'000'000
                                     : unit == StampUnit::kMicroseconds ? 1'000
                                                                        : 1;
    std::vector<Stamp> out;
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        const auto last = line.find_last_not_of(" \t\r");
        const std::string text = line.substr(first, last - first + 1);
        Stamp t = 0;
        std::int64_t whole = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), whole);
        if (ec == std::errc() && end == text.data() + text.size()) {
            if (__builtin_mul_overflow(whole, ns_per_unit, &t))
                PERCEPT_THROW("{}:{}: {} is outside the 64-bit nanosecond range", file.string(), number, text);
        } else {
            char* stop = nullptr;
            const double v = std::strtod(text.c_str(), &stop);
            if (stop != text.c_str() + text.size() || !std::isfinite(v))
                PERCEPT_THROW("{}:{}: '{}' is not a time", file.string(), number, text);
            const double ns = v * double(ns_per_unit);
            if (!(std::abs(ns) < 9.2e18))
                PERCEPT_THROW("{}:{}: {} is outside the 64-bit nanosecond range", file.string(), number, text);
            t = static_cast<Stamp>(std::llround(ns));
        }
        if (!out.empty() && t <= out.back())
            PERCEPT_THROW("{}:{}: {} is not later than the time before it", file.string(), number, text);
        out.push_back(t);
    }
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
        std::vector<Stamp> stamps;
        if (!ci.stamps.empty()) stamps = ReadStampFile(ci.stamps, options.stamp_unit);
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
            // first + the file's time, or first + i / rate; an error where it leaves the int64 range.
            if (!ci.stamps.empty() && n >= stamps.size())
                PERCEPT_THROW("camera '{}': the stamp file {} has {} times, but frame {} exists", cam.id,
                              ci.stamps.string(), stamps.size(), n);
            const bool in_range = !ci.stamps.empty() ? !__builtin_add_overflow(options.first_stamp_ns, stamps[n], &f.stamp_ns)
                                  : std::abs(offset_ns) < 9.2e18 &&
                                        !__builtin_add_overflow(options.first_stamp_ns,
                                                                static_cast<Stamp>(std::llround(offset_ns)), &f.stamp_ns);
            if (!in_range)
                PERCEPT_THROW("camera '{}': frame {} would be stamped outside the 64-bit nanosecond range", cam.id, n);
            writer.Write(f);
        }
        if (n == 0) PERCEPT_THROW("camera '{}': no frames read from {}", cam.id, (cam.has_color ? ci.color : ci.depth).string());
        if (!ci.stamps.empty() && n != stamps.size() && !(options.max_frames && n == options.max_frames))
            PERCEPT_THROW("camera '{}': the stamp file {} has {} times for {} frames", cam.id, ci.stamps.string(),
                          stamps.size(), n);
        summary.frames.push_back(n);
    }
    writer.Close();
    return summary;
}

}  // namespace percept::io
