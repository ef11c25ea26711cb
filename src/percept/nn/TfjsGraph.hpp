#pragma once
/// The parsed form of a TensorFlow.js graph model (model.json + binary weight shards), with
/// all weights dequantized to float. Independent of any inference engine; TfjsImporter turns it
/// into an OpenCV DNN network.
///
/// Format (tfjs-converter "graph-model"): model.json holds `modelTopology.node[]` (a TensorFlow
/// GraphDef as JSON: name, op, input[], attr{}) and `weightsManifest[]` (groups of shard file
/// paths and weight entries name/shape/dtype/quantization, laid end to end in the concatenated
/// shards of the group).

#include "percept/nn/Tensor.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace percept::nn {

/// One attribute value of a GraphDef node, reduced to what the importer needs.
struct TfjsAttr {
    std::string s;                ///< strings (base64-decoded)
    std::vector<std::string> list_s;
    std::vector<std::int64_t> list_i;
    std::vector<double> list_f;
    std::optional<std::int64_t> i;
    std::optional<double> f;
    std::optional<bool> b;
    std::string type;             ///< for "type" attributes, e.g. "DT_FLOAT"
};

struct TfjsNode {
    std::string name;
    std::string op;
    std::vector<std::string> inputs;  ///< data inputs only ("^control" inputs dropped), ":0" kept
    std::map<std::string, TfjsAttr> attr;

    const TfjsAttr* Find(const std::string& key) const;
    /// The string attribute, or fallback when absent.
    std::string String(const std::string& key, const std::string& fallback = "") const;
    std::vector<std::int64_t> Ints(const std::string& key) const;
};

struct TfjsGraph {
    std::string format;        ///< "graph-model"
    std::string generated_by;  ///< provenance strings from model.json
    std::string converted_by;
    std::vector<TfjsNode> nodes;                 ///< in file order
    std::map<std::string, Tensor> weights;       ///< Const name -> value (float)
    std::vector<std::string> signature_inputs;   ///< from "signature", when present
    std::vector<std::string> signature_outputs;

    const TfjsNode* FindNode(const std::string& name) const;
};

/// Reads model.json and its shards. Throws percept::Error naming the file and what is wrong:
/// not JSON, not a graph model, a shard missing or of the wrong size, an unknown dtype.
TfjsGraph ReadTfjsGraph(const std::filesystem::path& model_json);

/// Reads a bare weights manifest (a JSON list of groups of shard paths and weight entries, as
/// face-api ships its models) and its shards: the weights only, no graph. Shards must lie beside
/// the manifest. Throws percept::Error naming the file and what is wrong.
std::map<std::string, Tensor> ReadTfjsWeightsManifest(const std::filesystem::path& manifest_json);

/// Decodes the concatenated bytes of one manifest group into named float tensors (exposed for
/// tests). dtype float32/int32 as stored; quantization uint8/uint16 (value = min + scale*q) and
/// float16.
std::map<std::string, Tensor> DecodeTfjsWeights(const std::string& manifest_group_json,
                                                const std::vector<std::uint8_t>& bytes,
                                                const std::string& what);

/// "Conv/Relu6:0" -> {"Conv/Relu6", 0}
std::pair<std::string, int> SplitTensorName(const std::string& input);

}  // namespace percept::nn
