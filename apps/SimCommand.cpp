// percept sim: the simulated camera network (docs/simulation.md).
#include "Commands.hpp"
#include "Paths.hpp"

#include "percept/core/BuildInfo.hpp"
#include "percept/core/Error.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/Preview.hpp"
#include "percept/sim/Simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <unistd.h>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

struct Options {
    std::string scenario, out, preview, preview_format = "png";
    bool list = false, overwrite = false, no_labels = false, quiet = false, png_color = false;
    double duration_s = 0, at_s = 2.0;
    int threads = 0;
};

int List() {
    std::vector<fs::path> files;
    for (const fs::path& d : ScenarioDirs()) {
        std::error_code ec;
        if (!fs::is_directory(d, ec)) continue;
        for (const auto& e : fs::directory_iterator(d)) {
            if (e.path().extension() != ".yaml") continue;
            const bool dup = std::any_of(files.begin(), files.end(), [&](const fs::path& f) {
                return f.stem() == e.path().stem();
            });
            if (!dup) files.push_back(e.path());
        }
    }
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) { return a.stem() < b.stem(); });
    if (files.empty()) std::cout << "no scenarios found\n";
    for (const fs::path& f : files) {
        try {
            const sim::Scenario s = sim::LoadScenario(f);
            std::cout << fmt::format("{:<24} {}\n", f.stem().string(), s.description);
        } catch (const Error& e) {
            std::cout << fmt::format("{:<24} (invalid: {})\n", f.stem().string(), e.what());
        }
    }
    return kOk;
}

int Preview(sim::Simulator& simulator, const Options& o) {
    fs::create_directories(o.preview);
    const auto& cams = simulator.network().cameras;
    for (std::size_t c = 0; c < cams.size(); ++c) {
        const sim::SimFrame f = simulator.Render(c, 0, std::min(o.at_s, simulator.scenario().duration_s));
        const std::string stem = (fs::path(o.preview) / cams[c].id).string();
        const std::string ext = "." + o.preview_format;
        const auto& sensor = simulator.scenario().cameras[c].sensor;
        io::WriteColor(stem + "_depth" + ext, io::FalseColorDepth(f.frame.depth, 0.001, sensor.min_range_m,
                                                                  sensor.max_range_m));
        if (!f.frame.ir.empty()) io::WriteColor(stem + "_ir" + ext, io::StretchIr(f.frame.ir));
        if (!f.frame.color.empty()) io::WriteColor(stem + "_color" + ext, f.frame.color);
        // Labels stay lossless: JPEG would blur the part boundaries.
        if (!f.truth.parts.empty()) io::WriteColor(stem + "_labels.png", io::LabelColors(f.truth.parts));
        std::cout << "wrote " << stem << "_*" << ext << "\n";
    }
    return kOk;
}

int Run(const Options& o) {
    if (o.list) return List();
    if (o.scenario.empty()) PERCEPT_THROW("give --scenario NAME (see percept sim --list)");
    sim::Scenario scenario = sim::LoadScenario(FindScenario(o.scenario));
    if (o.duration_s > 0) scenario.duration_s = o.duration_s;
    sim::SimOptions so;
    so.labels = !o.no_labels;
    sim::Simulator simulator(std::move(scenario), so);
    if (!o.preview.empty()) return Preview(simulator, o);
    if (o.out.empty()) PERCEPT_THROW("give --out DIR (or --preview DIR)");
    io::RecordingWriterOptions wo;
    wo.overwrite = o.overwrite;
    wo.color_extension = o.png_color ? ".png" : ".jpg";
    const auto& s = simulator.scenario();
    if (!o.quiet) {
        std::cerr << fmt::format("simulating {}: {} camera(s), {} people, {:.1f} s, {} frames\n", s.name,
                                 s.cameras.size(), s.people.size(), s.duration_s, simulator.FrameCount());
    }
    // A live counter on a terminal; a line per tenth in logs.
    const bool tty = isatty(2) != 0;
    std::size_t last_tenth = 0;
    const auto stats = simulator.WriteRecording(o.out, wo, o.threads, [&](std::size_t done, std::size_t total) {
        if (o.quiet) return;
        if (tty) {
            std::cerr << fmt::format("\r  {}/{} frames", done, total) << std::flush;
        } else if (total > 0 && done * 10 / total > last_tenth) {
            last_tenth = done * 10 / total;
            std::cerr << fmt::format("  {}/{} frames\n", done, total);
        }
    });
    if (!o.quiet && tty) std::cerr << '\n';
    std::cout << fmt::format("wrote {}: {} frames in {:.1f} s ({:.0f} frames/s)\n", o.out, stats.frames,
                             stats.seconds, stats.frames / std::max(1e-9, stats.seconds));
    return kOk;
}

}  // namespace

void AddSimCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "sim", "Simulate an RGB-D camera network (people, motions, sensors) and write a recording "
               "with ground truth (docs/simulation.md).");
    cmd->add_option("--scenario", o->scenario, "scenario name (see --list) or YAML file");
    cmd->add_option("--out", o->out, "recording folder to write");
    cmd->add_flag("--list", o->list, "list the built-in scenarios, one line each");
    cmd->add_option("--duration", o->duration_s, "override the scenario's duration (s, at most 36000)")
        ->check(Positive())->check(Seconds());
    cmd->add_option("--threads", o->threads, "rendering threads (0: one per core)")->capture_default_str();
    cmd->add_flag("--overwrite", o->overwrite, "replace a recording already in --out");
    cmd->add_flag("--no-labels", o->no_labels, "do not write label images");
    cmd->add_flag("--png-color", o->png_color,
                  "store color as lossless PNG (default JPEG quality 95: 8x smaller, 9x faster)");
    cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
    cmd->add_option("--preview", o->preview,
                    "instead of a recording, write one frame per camera as pictures into this folder "
                    "(depth in false color, IR, color, body-part labels)");
    cmd->add_option("--at", o->at_s, "time of the preview frame (s)")->capture_default_str();
    cmd->add_option("--preview-format", o->preview_format, "png or jpg")
        ->check(CLI::IsMember({"png", "jpg"}))->capture_default_str();
    cmd->callback([&run, o] { run = [o] { return Run(*o); }; });
}

}  // namespace percept::apps
