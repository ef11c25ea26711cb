// percept record: a live sensor to the recording format.
#include "Commands.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/io/LiveSource.hpp"
#include "percept/io/Recording.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop = true; }

struct Options {
    std::string sensor = "openni2", uri, out, camera = "cam0";
    int width = 640, height = 480, fps = 30, timeout_ms = 3000;
    double duration_s = 0;
    long long frames = 0;
    bool no_color = false, ir = false, overwrite = false;
};

int Run(const Options& o) {
    io::LiveSourceConfig c;
    c.uri = o.uri;
    c.camera_id = o.camera;
    c.width = o.width;
    c.height = o.height;
    c.fps = o.fps;
    c.color = !o.no_color;
    c.ir = o.ir;
    auto source = io::OpenOpenNI2(c);
    NetworkInfo net;
    net.name = "recorded";
    net.cameras.push_back(source->camera());
    io::RecordingWriterOptions wo;
    wo.overwrite = o.overwrite;
    io::RecordingWriter writer(o.out, net, wo);
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const auto start = std::chrono::steady_clock::now();
    long long n = 0;
    Stamp last = 0;
    while (!g_stop) {
        if (o.frames > 0 && n >= o.frames) break;
        if (o.duration_s > 0 &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= o.duration_s) {
            break;
        }
        auto f = source->Next(o.timeout_ms);
        if (!f) {
            writer.Close();
            PERCEPT_THROW("the sensor sent no frame for {} ms; {} frames were written to {}", o.timeout_ms, n, o.out);
        }
        if (n > 0 && f->stamp_ns <= last) {
            log::WarnLimited("record-stamp", 5.0, "dropped a frame whose stamp does not increase");
            continue;
        }
        last = f->stamp_ns;
        writer.Write(*f);
        ++n;
    }
    writer.Close();
    std::cout << fmt::format("wrote {}: {} frames from {}\n", o.out, n, source->camera().sensor);
    return kOk;
}

}  // namespace

void AddRecordCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "record", "Record a live RGB-D sensor (OpenNI2: Kinect v1, Xtion, Orbbec, or an .oni file) "
                  "into the recording format until --duration, --frames or Ctrl-C.");
    cmd->add_option("--sensor", o->sensor, "sensor driver")->check(CLI::IsMember({"openni2"}))->capture_default_str();
    cmd->add_option("--uri", o->uri, "device URI or .oni file (default: the first device)");
    cmd->add_option("--out", o->out, "recording folder to create")->required();
    cmd->add_option("--camera", o->camera, "camera id")->capture_default_str();
    cmd->add_option("--width", o->width, "image width")->capture_default_str();
    cmd->add_option("--height", o->height, "image height")->capture_default_str();
    cmd->add_option("--fps", o->fps, "frame rate")->capture_default_str();
    cmd->add_option("--duration", o->duration_s, "seconds to record (0: until Ctrl-C)")->check(Seconds());
    cmd->add_option("--frames", o->frames, "frames to record (0: no limit)");
    cmd->add_option("--timeout-ms", o->timeout_ms, "fail when the sensor is silent this long")->capture_default_str();
    cmd->add_flag("--no-color", o->no_color, "depth only");
    cmd->add_flag("--ir", o->ir, "also record the IR stream");
    cmd->add_flag("--overwrite", o->overwrite, "replace a recording already in --out");
    cmd->callback([&run, o] { run = [o] { return Run(*o); }; });
}

}  // namespace percept::apps
