// The percept command line: one subcommand per job. Exit codes: 0 ok, 1 runtime failure,
// 2 usage error. Errors go to stderr as one line starting "percept: ".
#include "Commands.hpp"

#include "percept/core/BuildInfo.hpp"
#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"

#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

namespace {

// CLI11's number checks let "nan" and "inf" through (a --duration nan ran the default): every
// floating-point option given must be finite. Returns "--option value" of the first that is not.
std::string NonFiniteOption(const CLI::App& app) {
    for (const CLI::Option* opt : app.get_options()) {
        if (opt->count() == 0 || opt->get_type_name().find("FLOAT") == std::string::npos) continue;
        for (const std::string& r : opt->results()) {
            char* end = nullptr;
            const double v = std::strtod(r.c_str(), &end);
            if (end != r.c_str() && !std::isfinite(v)) return opt->get_name() + " " + r;
        }
    }
    for (const CLI::App* sub : app.get_subcommands()) {
        const std::string s = NonFiniteOption(*sub);
        if (!s.empty()) return s;
    }
    return {};
}

// The first word that names no command where one is required ("percept frobnicate --help",
// "percept recording frobnicate"): CLI11 would print the parent's help for --help and exit 0.
// Returns "" when the command words are all known.
std::string UnknownCommand(const CLI::App& app, int argc, char** argv) {
    const CLI::App* at = &app;
    int i = 1;
    while (i + 1 < argc && std::string(argv[i]) == "--log-level") i += 2;  // the global option before the command
    // Each command word must follow its parent's right away; after an option, stop (its value
    // could be any word).
    for (; i < argc && argv[i][0] != '-'; ++i) {
        const std::string word = argv[i];
        const auto subs = at->get_subcommands({});
        const CLI::App* next = nullptr;
        for (const CLI::App* sub : subs)
            if (sub->get_name() == word) next = sub;
        if (!next) {
            if (subs.empty() || at->get_require_subcommand_min() == 0) return {};  // a positional argument
            return at == &app ? "unknown command '" + word + "'"
                              : "unknown command '" + at->get_name() + " " + word + "'";
        }
        at = next;
    }
    return {};
}

}  // namespace

int main(int argc, char** argv) {
    using namespace percept;
    CLI::App app{
        "percept: real-time perception of humans from RGB-D camera networks.\n"
        "Run 'percept <command> --help' for the options of a command."};
    app.name("percept");
    app.require_subcommand(1);
    app.fallthrough();  // global options (--log-level) may follow the subcommand
    app.set_version_flag("--version", std::string(build::kVersion));
    std::string level = "info";
    app.add_option("--log-level", level, "trace, debug, info, warn, error or off")
        ->capture_default_str();

    apps::Runner run;
    apps::AddInfoCommand(app, run);
    apps::AddRecordingCommand(app, run);
    apps::AddSimCommand(app, run);
    apps::AddCloudCommand(app, run);
    apps::AddRecordCommand(app, run);
    apps::AddPoseCommand(app, run);
    apps::AddEvalCommand(app, run);
    apps::AddDemoCommand(app, run);
    apps::AddRunCommand(app, run);
    apps::AddDetectCommand(app, run);
    apps::AddTrainCommand(app, run);
    apps::AddFallCommand(app, run);
    apps::AddFacesCommand(app, run);
    apps::AddCalibrateCommand(app, run);
    apps::AddNodeCommand(app, run);
    apps::AddMasterCommand(app, run);
    apps::AddViewCommand(app, run);
    apps::AddSkeletonCommand(app, run);
    apps::AddConfigCommand(app, run);

    if (const std::string unknown = UnknownCommand(app, argc, argv); !unknown.empty()) {
        std::cerr << "percept: usage error: " << PrintableMessage(unknown) << " (see percept --help)\n";
        return apps::kUsage;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "percept: usage error: " << PrintableMessage(e.what()) << " (see percept --help)\n";
        return apps::kUsage;
    }
    if (const std::string bad = NonFiniteOption(app); !bad.empty()) {
        std::cerr << "percept: usage error: " << bad << ": must be a finite number (see percept --help)\n";
        return apps::kUsage;
    }
    const auto parsed = log::ParseLevel(level);
    if (!parsed) {
        std::cerr << "percept: usage error: --log-level '" << level
                  << "' is not one of trace, debug, info, warn, error, off\n";
        return apps::kUsage;
    }
    log::SetLevel(*parsed);
    try {
        return run ? run() : apps::kUsage;
    } catch (const Error& e) {
        std::cerr << "percept: error: " << PrintableMessage(e.what()) << '\n';
    } catch (const std::exception& e) {
        std::cerr << "percept: internal error: " << PrintableMessage(e.what()) << '\n';
    }
    return apps::kFailure;
}
