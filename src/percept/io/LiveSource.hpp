#pragma once
/// Live RGB-D sensors. OpenNI2 (Kinect v1, Asus Xtion, PrimeSense, Orbbec and other OpenNI2
/// devices, and OpenNI .oni recordings through OpenNI2's file driver) when percept is built with
/// PERCEPT_WITH_OPENNI2 (on by default when libopenni2-dev is found).

#include "percept/core/Camera.hpp"
#include "percept/core/Frame.hpp"

#include <memory>
#include <optional>
#include <string>

namespace percept::io {

struct LiveSourceConfig {
    std::string uri;            ///< device URI or .oni file; empty: the first device found
    std::string camera_id = "cam0";
    int width = 640, height = 480, fps = 30;
    bool depth = true, color = true, ir = false;
    /// Ask the device to register depth to color (hardware registration), so that the color
    /// image is pixel-aligned with the depth image.
    bool register_depth_to_color = true;
};

/// A stream of frames from a live sensor.
class FrameSource {
public:
    virtual ~FrameSource() = default;
    /// The next frame, waiting at most `timeout_ms`; nullopt on timeout (the caller decides
    /// whether a silent camera is an error). Throws percept::Error when the device fails.
    virtual std::optional<Frame> Next(int timeout_ms) = 0;
    virtual const CameraInfo& camera() const = 0;
};

/// True when this build has the OpenNI2 driver.
bool OpenNI2Built();

/// Opens an OpenNI2 device. Throws percept::Error when the build has no OpenNI2 ("built without
/// OpenNI2"), when no device is connected, or when a stream cannot be started with the asked
/// mode; the message says which and what to do.
std::unique_ptr<FrameSource> OpenOpenNI2(const LiveSourceConfig& config);

}  // namespace percept::io
