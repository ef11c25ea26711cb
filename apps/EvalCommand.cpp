// percept eval: the accuracy of the main job against ground truth on a simulated scenario, for
// 1, 2, 4 cameras and the UKF tracker against the seed's baselines.
#include "Commands.hpp"
#include "JsonStats.hpp"
#include "Paths.hpp"

#include "percept/core/Error.hpp"
#include "percept/eval/Experiment.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

struct Options {
    std::string scenario = "office-4cam", config, out, json;
    double duration_s = 30;
    std::vector<int> cameras = {1, 2, 4};
    int reference = 0;
};

nlohmann::json ToJson(const eval::ExperimentResult& r) {
    nlohmann::json j = {{"scenario", r.scenario_name}, {"duration_s", r.duration_s}, {"frames", r.frames},
                        {"render_seconds", r.render_seconds}, {"master_seconds", r.master_seconds}};
    for (const auto& m : r.results)
        j["results"].push_back({{"cameras", m.cameras}, {"method", m.method}, {"mpjpe_m", apps::ToJson(m.mpjpe_m)},
                                {"reprojection_px", apps::ToJson(m.reprojection_px)}, {"mot", apps::ToJson(m.mot)}});
    for (const auto& st : r.settings)
        j["settings"].push_back({{"cameras", st.cameras}, {"tracker", apps::ToJson(st.tracker)},
                                 {"master", apps::ToJson(st.master)}});
    return j;
}

int Run(const Options& o) {
    eval::ExperimentConfig c;
    c.scenario = FindScenario(o.scenario);
    c.duration_s = o.duration_s;
    c.camera_counts = o.cameras;
    c.reference_camera = static_cast<std::size_t>(o.reference);
    if (!o.config.empty()) c.pipeline = pipeline::LoadPipelineConfig(o.config);
    const auto r = eval::RunExperiment(c, [](const std::string& s) { std::cerr << "eval: " << s << "\n"; });
    const std::string md = eval::MarkdownReport(r, c);
    std::cout << md;
    std::cout << fmt::format("\n{} frames rendered and run through the nodes in {:.1f} s; all master runs {:.1f} s\n",
                             r.frames, r.render_seconds, r.master_seconds);
    if (!o.out.empty()) {
        std::ofstream f(o.out);
        if (!f) PERCEPT_THROW("cannot write {}", o.out);
        f << md;
    }
    if (!o.json.empty()) {
        std::ofstream f(o.json);
        if (!f) PERCEPT_THROW("cannot write {}", o.json);
        f << ToJson(r).dump(2) << "\n";
    }
    return kOk;
}

}  // namespace

void AddEvalCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "eval", "Score the main job against ground truth on a simulated scenario: MPJPE, reprojection error on a "
                "reference camera, CLEAR MOT; for several camera counts; the UKF tracker against MAF_30, MAF_40 "
                "and the per-frame average of single-view skeletons (same association).");
    cmd->add_option("--scenario", o->scenario, "scenario name or YAML file")->capture_default_str();
    cmd->add_option("--duration", o->duration_s, "seconds of the scenario to run (0: all of it)")->capture_default_str();
    cmd->add_option("--cameras", o->cameras, "camera counts to compare (the first n cameras)")
        ->delimiter(',')->capture_default_str();
    cmd->add_option("--reference", o->reference, "index of the reference camera")->capture_default_str();
    cmd->add_option("--config", o->config, "pipeline YAML (config/pipeline.yaml)")->check(CLI::ExistingFile);
    cmd->add_option("--out", o->out, "also write the Markdown report here");
    cmd->add_option("--json", o->json, "also write every number as JSON here");
    cmd->callback([&run, o] { run = [o] { return Run(*o); }; });
}

}  // namespace percept::apps
