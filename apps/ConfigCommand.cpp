// percept config: the main job's configuration keys, from the one table that parses them.
#include "Commands.hpp"

#include "percept/pipeline/PipelineConfig.hpp"

#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

struct Options {
    std::string config;
};

}  // namespace

void AddConfigCommand(CLI::App& app, Runner& run) {
    CLI::App* cmd = app.add_subcommand(
        "config", "The main job's configuration: every key, its default and its rule.");
    cmd->require_subcommand(1);

    auto o = std::make_shared<Options>();
    CLI::App* show = cmd->add_subcommand(
        "show",
        "Print a pipeline YAML with every key and its documentation: the defaults "
        "(config/pipeline.yaml), "
        "or the effective configuration of --config FILE (absent keys at their defaults).");
    show->add_option("--config", o->config, "pipeline YAML to read (errors name its line and key)")
        ->check(CLI::ExistingFile);
    show->callback([&run, o] {
        run = [o] {
            const pipeline::PipelineConfig c = o->config.empty()
                                                   ? pipeline::PipelineConfig{}
                                                   : pipeline::LoadPipelineConfig(o->config);
            std::cout << pipeline::PipelineConfigYaml(c);
            return static_cast<int>(kOk);
        };
    });

    CLI::App* reference = cmd->add_subcommand("reference",
                                              "Print the reference of every key in Markdown: "
                                              "default, allowed values, meaning (docs/config.md).");
    reference->callback([&run] {
        run = [] {
            std::cout << pipeline::PipelineConfigReference();
            return static_cast<int>(kOk);
        };
    });
}

}  // namespace percept::apps
