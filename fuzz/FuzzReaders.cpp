// One libFuzzer target per reader, selected at build time by PERCEPT_FUZZ_TARGET (fuzz/CMakeLists.txt):
// the same file compiled once per target keeps every harness in one place.
#include "FuzzSupport.hpp"

#include "percept/detect/PersonClassifier.hpp"
#include "percept/fall/FallModel.hpp"
#include "percept/fusion/BodyPartForest.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/CalibrationFormats.hpp"
#include "percept/io/OccupancyMapIo.hpp"
#include "percept/io/PointCloudIo.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/TrackStream.hpp"
#include "percept/nn/TfjsGraph.hpp"
#include "percept/pipeline/PipelineConfig.hpp"
#include "percept/sim/Scenario.hpp"

#include <algorithm>

using namespace percept;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string target = PERCEPT_FUZZ_TARGET;
    if (target == "network_yaml")
        return fuzz::Expect([&] { io::ParseNetworkYaml(fuzz::Text(data, size), "fuzz.yaml"); });
    if (target == "pipeline_yaml")
        return fuzz::Expect([&] { pipeline::ParsePipelineConfig(fuzz::Text(data, size), "fuzz.yaml"); });
    if (target == "scenario_yaml")
        return fuzz::Expect([&] { sim::ParseScenario(fuzz::Text(data, size), "fuzz.yaml"); });
    if (target == "pcd") return fuzz::Expect([&] { io::ReadCloud(fuzz::AsFile(data, size, "cloud.pcd")); });
    if (target == "ply") return fuzz::Expect([&] { io::ReadCloud(fuzz::AsFile(data, size, "cloud.ply")); });
    if (target == "intrinsics") {
        // The same bytes as a YAML (percept, ROS camera_info) and as a PCL grabber XML.
        fuzz::Expect([&] { io::ReadIntrinsics(fuzz::AsFile(data, size, "camera.yaml")); });
        return fuzz::Expect([&] { io::ReadIntrinsics(fuzz::AsFile(data, size, "camera.xml"), {640, 480}); });
    }
    if (target == "calibration_formats") {
        fuzz::Expect([&] { io::ReadShelfCalibration(fuzz::AsFile(data, size, "calibration.json")); });
        fuzz::Expect([&] { io::ReadPanopticCalibration(fuzz::AsFile(data, size, "calibration_x.json")); });
        return fuzz::Expect([&] { io::ReadOpenCvCalibration({fuzz::AsFile(data, size, "camera.yml")}); });
    }
    if (target == "tfjs_weights") {
        // A manifest group (JSON) and the shard bytes, split at the first NUL.
        const auto* nul = std::find(data, data + size, std::uint8_t{0});
        const std::string manifest(reinterpret_cast<const char*>(data), static_cast<std::size_t>(nul - data));
        const std::vector<std::uint8_t> bytes(nul == data + size ? nul : nul + 1, data + size);
        return fuzz::Expect([&] { nn::DecodeTfjsWeights(manifest, bytes, "fuzz"); });
    }
    if (target == "tfjs_model") return fuzz::Expect([&] { nn::ReadTfjsGraph(fuzz::AsFile(data, size, "model.json")); });
    if (target == "body_part_forest")
        return fuzz::Expect([&] { fusion::BodyPartForest::Load(fuzz::AsFile(data, size, "forest.bpf")); });
    if (target == "fall_model")
        return fuzz::Expect([&] { fall::FallModel::Load(fuzz::AsFile(data, size, "model.yaml"), fall::ModelKind::kPatch); });
    if (target == "person_classifier")
        return fuzz::Expect([&] { detect::HogSvmClassifier::Load(fuzz::AsFile(data, size, "classifier.yaml")); });
    if (target == "occupancy_map") return fuzz::Expect([&] { io::ReadOccupancyMap(fuzz::AsFile(data, size, "map.yaml")); });
    if (target == "track_stream") return fuzz::Expect([&] { io::ParseTrackStreamLine(fuzz::Text(data, size)); });
    if (target == "recording") {
        // A recording folder from one input: network.yaml, cam0/index.csv and
        // groundtruth/people.jsonl, split at NULs; the images it names do not exist.
        std::vector<std::string> parts(3);
        std::size_t k = 0;
        for (std::size_t i = 0; i < size; ++i) {
            if (data[i] == 0 && k + 1 < parts.size()) ++k;
            else parts[k].push_back(static_cast<char>(data[i]));
        }
        const auto dir = fuzz::AsFile(nullptr, 0, "unused").parent_path() / "recording";
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir / "cam0");
        std::filesystem::create_directories(dir / "groundtruth");
        std::ofstream(dir / "network.yaml") << parts[0];
        std::ofstream(dir / "cam0" / "index.csv") << parts[1];
        if (!parts[2].empty()) std::ofstream(dir / "groundtruth" / "people.jsonl") << parts[2];
        return fuzz::Expect([&] {
            io::RecordingReader reader(dir);
            for (int n = 0; n < 1000; ++n)
                if (!reader.Next()) break;
            if (reader.HasGroundTruth()) reader.ReadGroundTruth();
        });
    }
    throw std::logic_error("unknown fuzz target " + target);
}
