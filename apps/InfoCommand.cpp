// percept info: what this build is and what it can find.
#include "Commands.hpp"
#include "Paths.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/core/BuildInfo.hpp"
#include "percept/view/ViewServer.hpp"
#include "percept/io/RosbagImport.hpp"
#include "percept/io/Versions.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <string_view>
#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

struct Options {
    bool json = false;
};

// Model files under a folder: TF.js graph models (a .json with a .bin of the same stem, or
// model.json), TF.js layers manifests (*-weights_manifest.json), ONNX, Caffe and dlib models.
std::vector<std::string> FindModels(const fs::path& dir) {
    std::vector<std::string> out;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return out;
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (!it->is_regular_file()) continue;
        const std::string name = it->path().filename().string();
        const std::string ext = it->path().extension().string();
        const bool tfjs = ext == ".json" && (name == "model.json" ||
                                             name.ends_with("-weights_manifest.json") ||
                                             fs::exists(fs::path(it->path()).replace_extension(".bin")));
        if (tfjs || ext == ".onnx" || ext == ".caffemodel" || ext == ".dat") {
            out.push_back(fs::relative(it->path(), dir).string());
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

int Run(const Options& o) {
    nlohmann::json j;
    j["version"] = build::kVersion;
    j["git"] = build::kGitDescribe;
    j["build_type"] = build::kBuildType;
    j["compiler"] = build::kCompiler;
    j["modules"] = nlohmann::json::array();
    for (std::string_view rest = build::kModules; !rest.empty();) {
        const auto comma = rest.find(", ");
        j["modules"].push_back(std::string(rest.substr(0, comma)));
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 2);
    }
    j["cuda_device"] = cloud::CudaStatus();
    j["cuda"] = build::kWithCuda ? nlohmann::json(build::kCudaCompiler) : nlohmann::json(nullptr);
    j["sensors"] = {{"openni2", build::kWithOpenNI2}, {"libfreenect2", false}};
    j["rosbag"] = io::RosbagSupported();
    const view::WebRootStatus web = view::FindWebRoot();
    j["viewer"] = {{"page", web.folder.empty() ? nlohmann::json(nullptr) : nlohmann::json(web.folder.string())}, {"three_js", web.three}};
    j["sanitizers"] = build::kWithSanitizers;
    j["libraries"] = {
        {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
                              EIGEN_MINOR_VERSION)},
        {"opencv", io::OpenCvVersion()},
        {"yaml-cpp", io::YamlCppVersion()},
        {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100,
                            FMT_VERSION % 100)}};
    nlohmann::json models = nlohmann::json::array();
    for (const fs::path& dir : ModelSearchPath()) {
        const auto found = FindModels(dir);
        models.push_back({{"folder", dir.string()},
                          {"exists", fs::is_directory(dir)},
                          {"models", found}});
    }
    j["model_folders"] = models;
    nlohmann::json data = nlohmann::json::array();
    for (const fs::path& dir : DataSearchPath()) {
        data.push_back({{"folder", dir.string()}, {"exists", fs::is_directory(dir)}});
    }
    j["data_folders"] = data;

    if (o.json) {
        std::cout << j.dump(2) << '\n';
        return kOk;
    }
    std::cout << fmt::format("percept {} ({}, {} build, {})\n", build::kVersion,
                             build::kGitDescribe, build::kBuildType, build::kCompiler);
    std::cout << "modules:   " << build::kModules << "\n";
    std::cout << "CUDA:      "
              << (build::kWithCuda ? std::string("enabled (") + build::kCudaCompiler +
                                         "); device: " + cloud::CudaStatus()
                                   : std::string("built without CUDA"))
              << '\n';
    std::cout << "sensors:   OpenNI2 " << (build::kWithOpenNI2 ? "built" : "not built (PERCEPT_WITH_OPENNI2)")
              << "; libfreenect2 (Kinect v2) not supported yet\n";
    std::cout << "ROS bags:  " << (io::RosbagSupported() ? "import built" : "not built (PERCEPT_WITH_ROSBAG)") << '\n';
    std::cout << "viewer:    "
              << (web.folder.empty() ? std::string("no page found (set PERCEPT_WEB_DIR)")
                                     : web.folder.string() + (web.three ? ", three.js fetched" : ", three.js missing: run scripts/fetch-web.sh"))
              << '\n';
    std::cout << fmt::format("libraries: Eigen {}, OpenCV {}, yaml-cpp {}, fmt {}\n",
                             j["libraries"]["eigen"].get<std::string>(), io::OpenCvVersion(),
                             io::YamlCppVersion(), j["libraries"]["fmt"].get<std::string>());
    std::cout << "models:\n";
    bool any_model = false;
    for (const auto& m : models) {
        const auto& list = m["models"];
        std::cout << fmt::format("  {} ({})\n", m["folder"].get<std::string>(),
                                 !m["exists"].get<bool>() ? "absent"
                                 : list.empty()           ? "no models"
                                                          : fmt::format("{} models", list.size()));
        for (const auto& name : list) std::cout << "    " << name.get<std::string>() << '\n';
        any_model = any_model || !list.empty();
    }
    if (!any_model) std::cout << "  none found: fetch them with scripts/fetch-models.sh\n";
    std::cout << "data folders:\n";
    for (const auto& d : data) {
        std::cout << fmt::format("  {} ({})\n", d["folder"].get<std::string>(),
                                 d["exists"].get<bool>() ? "found" : "absent");
    }
    return kOk;
}

}  // namespace

void AddInfoCommand(CLI::App& app, Runner& run) {
    auto opts = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "info", "Print the version, build options (CUDA, sensors), library versions, the models "
                "found and the data folders used.");
    cmd->add_flag("--json", opts->json, "print as JSON");
    cmd->callback([&run, opts] { run = [opts] { return Run(*opts); }; });
}

}  // namespace percept::apps
