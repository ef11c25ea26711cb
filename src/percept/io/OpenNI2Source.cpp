// OpenNI2 live capture (built with PERCEPT_WITH_OPENNI2).
#include "percept/core/Error.hpp"
#include "percept/io/LiveSource.hpp"

#if PERCEPT_WITH_OPENNI2
#include <OpenNI.h>
#endif

#include <cmath>
#include <cstring>

namespace percept::io {

#if PERCEPT_WITH_OPENNI2

namespace {

void Check(openni::Status s, const std::string& what) {
    if (s != openni::STATUS_OK) {
        PERCEPT_THROW("OpenNI2: {}: {}", what, openni::OpenNI::getExtendedError());
    }
}

// Pinhole intrinsics from the stream's field of view (what OpenNI2 reports).
Intrinsics FromFov(const openni::VideoStream& s, int w, int h) {
    const double hfov = s.getHorizontalFieldOfView(), vfov = s.getVerticalFieldOfView();
    PERCEPT_ENSURE(hfov > 0 && vfov > 0, "OpenNI2: the device reports no field of view");
    return Intrinsics(w, h, w / 2.0 / std::tan(hfov / 2), h / 2.0 / std::tan(vfov / 2), w / 2.0 - 0.5, h / 2.0 - 0.5);
}

class OpenNI2Source final : public FrameSource {
public:
    explicit OpenNI2Source(const LiveSourceConfig& c) : config_(c) {
        Check(openni::OpenNI::initialize(), "initializing");
        try {
            Open(c);
        } catch (...) {
            Close();  // the destructor does not run when construction fails
            throw;
        }
    }

    ~OpenNI2Source() override { Close(); }

private:
    void Open(const LiveSourceConfig& c) {
        if (c.uri.empty()) {
            openni::Array<openni::DeviceInfo> devices;
            openni::OpenNI::enumerateDevices(&devices);
            if (devices.getSize() == 0) {
                PERCEPT_THROW("OpenNI2: no device found (is the sensor plugged in, powered and allowed "
                              "by udev? an .oni file can be given as the URI)");
            }
        }
        Check(device_.open(c.uri.empty() ? openni::ANY_DEVICE : c.uri.c_str()),
              c.uri.empty() ? std::string("opening the device") : "opening " + c.uri);
        camera_.id = c.camera_id;
        camera_.sensor = std::string("openni2:") + device_.getDeviceInfo().getName();
        camera_.rate_hz = c.fps;
        camera_.has_depth = c.depth;
        camera_.has_color = c.color;
        camera_.has_ir = c.ir;
        if (c.depth) Start(depth_, openni::SENSOR_DEPTH, openni::PIXEL_FORMAT_DEPTH_1_MM, "depth");
        if (c.color) Start(color_, openni::SENSOR_COLOR, openni::PIXEL_FORMAT_RGB888, "color");
        if (c.ir) Start(ir_, openni::SENSOR_IR, openni::PIXEL_FORMAT_GRAY16, "IR");
        if (c.depth && c.color && c.register_depth_to_color &&
            device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
            Check(device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR), "registering depth to color");
            registered_ = true;
        }
        if (c.depth || c.ir) camera_.depth = FromFov(c.depth ? depth_ : ir_, c.width, c.height);
        if (c.color) camera_.color = registered_ ? camera_.depth : FromFov(color_, c.width, c.height);
        camera_.Validate();
        info_ = std::make_shared<const CameraInfo>(camera_);
    }

    void Close() {
        for (openni::VideoStream* s : {&depth_, &color_, &ir_}) {
            if (s->isValid()) {
                s->stop();
                s->destroy();
            }
        }
        if (device_.isValid()) device_.close();
        openni::OpenNI::shutdown();
    }

public:
    std::optional<Frame> Next(int timeout_ms) override {
        openni::VideoStream* primary = config_.depth ? &depth_ : (config_.color ? &color_ : &ir_);
        int ready = -1;
        openni::VideoStream* streams[] = {primary};
        if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, timeout_ms) != openni::STATUS_OK) {
            return std::nullopt;
        }
        Frame f;
        f.camera = info_;
        f.camera_id = camera_.id;
        openni::VideoFrameRef ref;
        Check(primary->readFrame(&ref), "reading a frame");
        f.stamp_ns = static_cast<Stamp>(ref.getTimestamp()) * 1000;  // device microseconds
        f.index = ref.getFrameIndex();
        if (config_.depth) Copy(ref, f.depth);
        if (config_.color && primary != &color_) Read(color_, f.color, 3);
        else if (config_.color) CopyColor(ref, f.color);
        if (config_.ir && primary != &ir_) Read(ir_, f.ir, 1);
        else if (config_.ir) Copy(ref, f.ir);
        return f;
    }

    const CameraInfo& camera() const override { return camera_; }

private:
    void Start(openni::VideoStream& s, openni::SensorType type, openni::PixelFormat format, const char* name) {
        Check(s.create(device_, type), std::string("creating the ") + name + " stream");
        openni::VideoMode mode = s.getVideoMode();
        mode.setResolution(config_.width, config_.height);
        mode.setFps(config_.fps);
        mode.setPixelFormat(format);
        Check(s.setVideoMode(mode), fmt::format("setting the {} stream to {}x{} at {} Hz", name, config_.width,
                                                config_.height, config_.fps));
        Check(s.start(), std::string("starting the ") + name + " stream");
    }

    static void Copy(const openni::VideoFrameRef& ref, Image<std::uint16_t>& out) {
        out.Resize(ref.getWidth(), ref.getHeight());
        const auto* src = static_cast<const std::uint8_t*>(ref.getData());
        for (int y = 0; y < ref.getHeight(); ++y) {
            std::memcpy(out.Row(y), src + static_cast<std::size_t>(y) * ref.getStrideInBytes(), ref.getWidth() * 2);
        }
    }

    static void CopyColor(const openni::VideoFrameRef& ref, ColorImage& out) {
        out.Resize(ref.getWidth(), ref.getHeight(), 3);
        const auto* src = static_cast<const std::uint8_t*>(ref.getData());
        for (int y = 0; y < ref.getHeight(); ++y) {
            std::memcpy(out.Row(y), src + static_cast<std::size_t>(y) * ref.getStrideInBytes(), ref.getWidth() * 3);
        }
    }

    template <typename T>
    void Read(openni::VideoStream& s, Image<T>& out, int channels) {
        openni::VideoFrameRef ref;
        if (s.readFrame(&ref) != openni::STATUS_OK) return;  // that stream has no frame yet
        if constexpr (sizeof(T) == 2) Copy(ref, out);
        else if (channels == 3) CopyColor(ref, out);
    }

    LiveSourceConfig config_;
    openni::Device device_;
    openni::VideoStream depth_, color_, ir_;
    bool registered_ = false;
    CameraInfo camera_;
    std::shared_ptr<const CameraInfo> info_;
};

}  // namespace

bool OpenNI2Built() { return true; }

std::unique_ptr<FrameSource> OpenOpenNI2(const LiveSourceConfig& config) {
    return std::make_unique<OpenNI2Source>(config);
}

#else

bool OpenNI2Built() { return false; }

std::unique_ptr<FrameSource> OpenOpenNI2(const LiveSourceConfig&) {
    PERCEPT_THROW("percept was built without OpenNI2 (install libopenni2-dev and configure with "
                  "-DPERCEPT_WITH_OPENNI2=ON)");
}

#endif

}  // namespace percept::io
