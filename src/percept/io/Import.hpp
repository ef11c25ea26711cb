#pragma once
/// Recordings made from several cameras' image files at once: per camera a folder of images or
/// a video for color and a folder of 16-bit images for depth, with one calibrated network
/// (docs/recording.md, `percept recording import-cameras`).
#include "percept/core/Camera.hpp"
#include "percept/core/Time.hpp"
#include "percept/core/Image.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/Recording.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace percept::io {

/// Color frames in order, as RGB: one photo, a folder of 8-bit images (PNG, JPEG, BMP, TIFF,
/// PPM, PGM; name order) or a video file (whatever OpenCV's video backends read).
class ColorFrames {
public:
    /// Throws percept::Error for a missing path, a folder without images or a file OpenCV
    /// cannot open as a video.
    explicit ColorFrames(const std::filesystem::path& path);
    ~ColorFrames();
    ColorFrames(ColorFrames&&) noexcept;
    ColorFrames& operator=(ColorFrames&&) noexcept;
    /// The next frame, nullopt after the last. A frame that is not 8-bit color, or not of
    /// `size` where its width or height is set, throws percept::Error naming it.
    std::optional<ColorImage> Next(const ExpectedSize& size = {});
    bool is_video() const;
    std::size_t count_hint() const;  ///< the folder's images; 0 for a video
    std::size_t position() const;    ///< frames returned so far

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// One camera's images. `color`: a folder of 8-bit images (PNG, JPEG, BMP, TIFF, PPM; taken in
/// name order) or a video file (whatever OpenCV's video backends read). `depth`: a folder of
/// 16-bit images in the camera's depth unit. At least one of the two.
struct CameraImages {
    std::string camera_id;
    std::filesystem::path color, depth;
    /// Optional: a text file with each frame's capture time, one per line (ReadStampFile), on
    /// a clock shared by the cameras. Without it frame i is stamped at i / rate.
    std::filesystem::path stamps;
};

/// The unit of the numbers in a stamp file.
enum class StampUnit { kSeconds, kMilliseconds, kMicroseconds, kNanoseconds };
/// "s", "ms", "us", "ns"; false for anything else.
bool ParseStampUnit(const std::string& text, StampUnit& out);

/// Reads a stamp file: one time per line (a decimal number in `unit`; an integer is read
/// exactly), blank lines and lines starting with '#' skipped. Throws percept::Error naming the
/// file and line for a line that is not a finite number, a time outside the 64-bit nanosecond
/// range, or a time not later than the one before.
std::vector<Stamp> ReadStampFile(const std::filesystem::path& file, StampUnit unit);

struct CameraImportOptions {
    /// Frame i of a camera is stamped first_stamp_ns + i / rate_hz; 0: each camera's rate_hz
    /// from the network. With a stamp file: first_stamp_ns + the file's i-th time.
    double rate_hz = 0;
    Stamp first_stamp_ns = 0;
    StampUnit stamp_unit = StampUnit::kSeconds;  ///< of the stamp files
    std::size_t max_frames = 0;  ///< per camera; 0: all
    RecordingWriterOptions writer;
};

struct CameraImportSummary {
    NetworkInfo network;                      ///< what the recording holds
    std::vector<std::size_t> frames;          ///< per camera of `network`
    std::vector<std::string> not_imported;    ///< cameras of the calibration without images
};

/// Writes a recording to `out` with the cameras of `calibration` that have images. Every image
/// must match its camera's calibrated size, a camera's color and depth must hold the same
/// number of frames, and a camera with depth needs depth intrinsics. Throws percept::Error
/// naming the camera and file; frames already written stay in `out`.
CameraImportSummary ImportCameras(const NetworkInfo& calibration, const std::vector<CameraImages>& images,
                                  const std::filesystem::path& out, const CameraImportOptions& options = {});

/// The image files of a folder that ImportCameras reads, in name order.
std::vector<std::filesystem::path> ImageFilesIn(const std::filesystem::path& dir);

}  // namespace percept::io
