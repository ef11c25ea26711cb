// The TF.js importer against reference runs of TF.js itself (fixtures made by
// tools/tfjs-reference), and its errors on bad models.
#include "TestSupport.hpp"
#include "TfjsFixture.hpp"

#include "percept/nn/ModelPath.hpp"
#include "percept/nn/Network.hpp"
#include "percept/nn/TfjsGraph.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

namespace percept::test {
namespace {

namespace fs = std::filesystem;

const fs::path kFixtures = fs::path(PERCEPT_SOURCE_DIR) / "tests" / "nn" / "fixtures";

// Agreement as the issue defines it: every sampled value within 1e-4 of the reference, relative
// to the largest magnitude of that tensor; and the whole-tensor sum within the same bound.
void ExpectAgrees(nn::Network& net, Reference ref, double rel_tol, bool image_input = false,
                  const std::vector<std::string>& skip = {}) {
    const auto input = image_input ? SyntheticImageInput(ref.input[1], ref.input[2], ref.input[3])
                                   : SyntheticInput(ref.input[1], ref.input[2], ref.input[3]);
    std::erase_if(ref.nodes, [&](const ReferenceNode& n) { return std::find(skip.begin(), skip.end(), n.name) != skip.end(); });
    std::vector<std::string> names;
    for (const auto& n : ref.nodes) names.push_back(n.name);
    const auto outs = net.Forward(input, names);
    ASSERT_EQ(outs.size(), ref.nodes.size());
    double worst = 0;
    std::string worst_name;
    for (std::size_t i = 0; i < outs.size(); ++i) {
        const auto& r = ref.nodes[i];
        const auto& t = outs[i];
        ASSERT_EQ(t.shape, r.shape) << r.name;
        const double scale = std::max(r.max_abs, 1e-6);
        for (const auto& [index, value] : r.samples) {
            ASSERT_LT(index, t.size());
            const double rel = std::abs(t.data[index] - value) / scale;
            if (rel > worst) worst = rel, worst_name = r.name;
            EXPECT_LE(rel, rel_tol) << r.name << " at " << index << ": " << t.data[index]
                                    << " vs reference " << value;
        }
        double sum = 0;
        for (float v : t.data) sum += v;
        EXPECT_LE(std::abs(sum - r.sum) / (scale * static_cast<double>(t.size())), rel_tol) << r.name;
    }
    std::cout << "largest relative difference " << worst << " (" << worst_name << ") over "
              << outs.size() << " nodes\n";
}

TEST(TfjsImport, EveryOpAgreesWithTfjs) {
    auto net = nn::Network::FromTfjs(kFixtures / "ops" / "model.json");
    const auto ref = LoadReference(kFixtures / "ops-reference.json");
    EXPECT_EQ(net.Nodes().size(), ref.nodes.size());
    ExpectAgrees(net, ref, 1e-4);
}

TEST(TfjsImport, PoseNetAgreesWithTfjsLayerByLayer) {
    const fs::path model = nn::TryFindModelFile(nn::kPoseNetModel);
    if (model.empty()) GTEST_SKIP() << "PoseNet not found: run scripts/fetch-models.sh";
    auto net = nn::Network::FromTfjs(model);
    EXPECT_EQ(net.InputShape(), (std::vector<int>{1, 385, 385, 3}));
    EXPECT_EQ(net.Outputs().size(), 4u);
    const auto ref = LoadReference(kFixtures / "posenet-reference.json");
    ASSERT_EQ(net.Nodes().size(), ref.nodes.size());
    ExpectAgrees(net, ref, 1e-4);
}

// MoveNet MultiPose cut at its six heads (its decoding graph is percept's C++), on a 192 x 256
// input of integers as the model takes them.
TEST(TfjsImport, MoveNetHeadsAgreeWithTfjs) {
    const fs::path model = nn::TryFindModelFile(nn::kMoveNetModel);
    if (model.empty()) GTEST_SKIP() << "MoveNet not found: run scripts/fetch-models.sh";
    const auto ref = LoadReference(kFixtures / "movenet-reference.json");
    nn::NetworkConfig c;
    for (const auto& n : ref.nodes)
        if (n.name.find("_0/conv2d_") != std::string::npos) c.outputs.push_back(n.name);
    ASSERT_EQ(c.outputs.size(), 6u);
    auto net = nn::Network::FromTfjs(model, c);
    EXPECT_EQ(net.Outputs().size(), 6u);
    EXPECT_EQ(net.InputShape(), (std::vector<int>{1, -1, -1, 3}));
    ExpectAgrees(net, ref, 1e-4, true, {"Identity"});
    // A whole import stops at the first op of the decoding graph, by name.
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(model), "is not supported");
    nn::NetworkConfig wrong;
    wrong.outputs = {"no/such/node"};
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(model, wrong), "no node 'no/such/node'");
}

TEST(TfjsImport, OutputsByNameWithOrWithoutSuffix) {
    auto net = nn::Network::FromTfjs(kFixtures / "ops" / "model.json");
    const auto input = SyntheticInput(21, 19, 3);
    const auto a = net.Forward(input, {"head"});
    const auto b = net.Forward(input, {"head:0"});
    ASSERT_EQ(a.size(), 1u);
    EXPECT_EQ(a[0].shape, (std::vector<int>{1, 9, 7, 4}));
    EXPECT_EQ(a[0].data, b[0].data);
    EXPECT_ERROR_CONTAINS(net.Forward(input, {"nope"}), "no tensor named 'nope'");
    EXPECT_ERROR_CONTAINS(net.Forward(SyntheticInput(21, 19, 4), {"head"}), "3 channels");
}

class BadModel : public ::testing::Test {
protected:
    void SetUp() override {
        fs::copy(kFixtures / "ops" / "model.json", dir_ / "model.json");
        fs::copy(kFixtures / "ops" / "model.bin", dir_ / "model.bin");
    }
    std::string Json() const { return ReadText(dir_ / "model.json"); }
    template <typename F>
    void Edit(F&& f) {
        auto j = nlohmann::json::parse(Json());
        f(j);
        WriteText(dir_ / "model.json", j.dump());
    }
    TempDir dir_;
};

TEST_F(BadModel, MissingFile) {
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "absent.json"), "does not exist");
}

TEST_F(BadModel, TruncatedJson) {
    const std::string s = Json();
    WriteText(dir_ / "model.json", s.substr(0, s.size() / 2));
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "is not valid JSON");
}

TEST_F(BadModel, NotAGraphModel) {
    WriteText(dir_ / "model.json", R"({"format": "layers-model", "modelTopology": {"config": {}}})");
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "not a TF.js graph model");
}

TEST_F(BadModel, MissingShard) {
    fs::remove(dir_ / "model.bin");
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "model.bin is missing");
}

TEST_F(BadModel, TruncatedShard) {
    fs::resize_file(dir_ / "model.bin", fs::file_size(dir_ / "model.bin") - 100);
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "truncated");
}

TEST_F(BadModel, ShardTooLong) {
    std::ofstream(dir_ / "model.bin", std::ios::app | std::ios::binary) << "extra";
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "do not belong");
}

TEST_F(BadModel, UnsupportedOpIsNamed) {
    Edit([](nlohmann::json& j) {
        for (auto& n : j["modelTopology"]["node"])
            if (n["op"] == "Tanh") n["op"] = "Softplus";
    });
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"),
                          "node 'tanh' (op Softplus): op 'Softplus' is not supported");
}

TEST_F(BadModel, WrongFilterRank) {
    // c1's filter declared 9x3x8 (same byte count, rank 3) in both the manifest and the node.
    Edit([](nlohmann::json& j) { j["weightsManifest"][0]["weights"][0]["shape"] = {9, 3, 8}; });
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "rank 4");
}

TEST_F(BadModel, UnknownDtype) {
    Edit([](nlohmann::json& j) { j["weightsManifest"][0]["weights"][0]["dtype"] = "complex64"; });
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "complex64");
}

// An integer attribute that is a string but not a number (std::stoll threw std::invalid_argument
// out of the reader; found by fuzz_tfjs_model).
TEST_F(BadModel, NonNumericIntegerAttributeIsNamed) {
    Edit([](nlohmann::json& j) {
        for (auto& n : j["modelTopology"]["node"])
            if (n["op"] == "Placeholder") n["attr"]["shape"]["shape"]["dim"][0]["size"] = "1x";
    });
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "attribute 'shape': the integer attribute '1x'");
}

TEST_F(BadModel, HugeWeightShapeIsRefusedBeforeAllocating) {
    Edit([](nlohmann::json& j) { j["weightsManifest"][0]["weights"][0]["shape"] = {1000, 1000, 1000}; });
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "more than 268435456 elements");
    Edit([](nlohmann::json& j) { j["weightsManifest"][0]["weights"][0]["shape"] = {-3, 4}; });
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "negative dimension");
}

TEST_F(BadModel, ShardPathsOutsideTheModelFolderAreRefused) {
    for (const char* path : {"/dev/zero", "../../etc/passwd", "sub/../../model.bin"}) {
        Edit([&](nlohmann::json& j) { j["weightsManifest"][0]["paths"] = {path}; });
        SCOPED_TRACE(path);
        EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "is not a file beside the model");
    }
    fs::create_directories(dir_ / "adir");
    Edit([&](nlohmann::json& j) { j["weightsManifest"][0]["paths"] = {"adir"}; });
    EXPECT_ERROR_CONTAINS(nn::Network::FromTfjs(dir_ / "model.json"), "adir");
}

TEST(TfjsWeights, DequantizesUint8Uint16AndFloat16) {
    const std::string manifest = R"({"paths": ["x"], "weights": [
        {"name": "a", "shape": [3], "dtype": "float32", "quantization": {"dtype": "uint8", "scale": 0.5, "min": -1.0}},
        {"name": "b", "shape": [2], "dtype": "float32", "quantization": {"dtype": "uint16", "scale": 0.25, "min": 2.0}},
        {"name": "c", "shape": [3], "dtype": "float32", "quantization": {"dtype": "float16"}},
        {"name": "d", "shape": [1], "dtype": "int32"}]})";
    std::vector<std::uint8_t> bytes = {0, 2, 255};
    for (std::uint16_t q : {std::uint16_t{0}, std::uint16_t{1000}}) {
        bytes.push_back(static_cast<std::uint8_t>(q & 0xFF));
        bytes.push_back(static_cast<std::uint8_t>(q >> 8));
    }
    for (std::uint16_t h : {std::uint16_t{0x3C00}, std::uint16_t{0xC000}, std::uint16_t{0x3555}}) {
        bytes.push_back(static_cast<std::uint8_t>(h & 0xFF));
        bytes.push_back(static_cast<std::uint8_t>(h >> 8));
    }
    const std::int32_t k = -7;
    bytes.resize(bytes.size() + 4);
    std::memcpy(bytes.data() + bytes.size() - 4, &k, 4);
    const auto w = nn::DecodeTfjsWeights(manifest, bytes, "test");
    EXPECT_EQ(w.at("a").data, (std::vector<float>{-1.f, 0.f, 126.5f}));
    EXPECT_EQ(w.at("b").data, (std::vector<float>{2.f, 252.f}));
    EXPECT_FLOAT_EQ(w.at("c").data[0], 1.f);
    EXPECT_FLOAT_EQ(w.at("c").data[1], -2.f);
    EXPECT_NEAR(w.at("c").data[2], 1.f / 3.f, 1e-3);
    EXPECT_EQ(w.at("d").data, (std::vector<float>{-7.f}));
}

TEST(ModelPath, MissingModelNamesTheFetchCommand) {
    EXPECT_ERROR_CONTAINS(nn::FindModelFile("no-such/model.json"), "scripts/fetch-models.sh");
    EXPECT_TRUE(nn::TryFindModelFile("no-such/model.json").empty());
}

}  // namespace
}  // namespace percept::test
