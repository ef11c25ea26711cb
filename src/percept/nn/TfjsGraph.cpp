#include "percept/nn/TfjsGraph.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"
#include "percept/core/Limits.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace percept::nn {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string Base64Decode(const std::string& in) {
    static const std::string kChars =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    int val = 0, bits = -8;
    for (char c : in) {
        if (c == '=') break;
        const auto pos = kChars.find(c);
        if (pos == std::string::npos) continue;
        val = (val << 6) + static_cast<int>(pos);
        bits += 6;
        if (bits >= 0) {
            out.push_back(static_cast<char>((val >> bits) & 0xFF));
            bits -= 8;
        }
    }
    return out;
}

// TF.js writes 64-bit integers as strings ("-1"); anything else there is malformed.
std::int64_t ToInt(const json& v) {
    if (!v.is_string()) return v.get<std::int64_t>();
    const std::string s = v.get<std::string>();
    std::int64_t out = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty())
        PERCEPT_THROW("the integer attribute '{}' is not a 64-bit integer", s.size() <= 32 ? s : s.substr(0, 29) + "...");
    return out;
}

TfjsAttr ParseAttr(const json& a) {
    TfjsAttr out;
    if (a.contains("s")) out.s = Base64Decode(a["s"].get<std::string>());
    if (a.contains("i")) out.i = ToInt(a["i"]);
    if (a.contains("f")) out.f = a["f"].get<double>();
    if (a.contains("b")) out.b = a["b"].get<bool>();
    if (a.contains("type")) out.type = a["type"].get<std::string>();
    if (a.contains("shape") && a["shape"].is_object() && a["shape"].contains("dim"))
        for (const auto& d : a["shape"]["dim"]) out.list_i.push_back(ToInt(d.value("size", json(-1))));
    if (a.contains("list")) {
        const json& l = a["list"];
        if (l.contains("s"))
            for (const auto& s : l["s"]) out.list_s.push_back(Base64Decode(s.get<std::string>()));
        if (l.contains("i"))
            for (const auto& i : l["i"]) out.list_i.push_back(ToInt(i));
        if (l.contains("f"))
            for (const auto& f : l["f"]) out.list_f.push_back(f.get<double>());
    }
    return out;
}

float HalfToFloat(std::uint16_t h) {
    const std::uint32_t sign = (h >> 15) & 1u, exp = (h >> 10) & 0x1Fu, mant = h & 0x3FFu;
    float v;
    if (exp == 0) {
        v = std::ldexp(static_cast<float>(mant), -24);
    } else if (exp == 31) {
        v = mant ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
    } else {
        v = std::ldexp(static_cast<float>(mant | 0x400u), static_cast<int>(exp) - 25);
    }
    return sign ? -v : v;
}

std::string ShapeText(const std::vector<int>& shape) {
    std::string s;
    for (std::size_t i = 0; i < shape.size(); ++i) {
        if (i) s += 'x';
        s += std::to_string(shape[i]);
    }
    return s.empty() ? std::string("scalar") : s;
}

std::vector<std::uint8_t> ReadAll(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) PERCEPT_THROW("cannot open {}", p.string());
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The weights of one manifest group from its concatenated shards (json exceptions escape).
std::map<std::string, Tensor> DecodeWeights(const json& group, const std::vector<std::uint8_t>& bytes,
                                            const std::string& what);

}  // namespace

std::string Tensor::ShapeString() const { return ShapeText(shape); }

std::vector<float> FilterToOihw(const Tensor& w, bool depthwise) {
    PERCEPT_ENSURE(w.shape.size() == 4, "a conv filter must have rank 4, got {}", w.ShapeString());
    const int kh = w.shape[0], kw = w.shape[1], cin = w.shape[2], cm = w.shape[3];
    const int in_per_group = depthwise ? 1 : cin;
    std::vector<float> out(w.data.size());
    for (int y = 0; y < kh; ++y)
        for (int x = 0; x < kw; ++x)
            for (int c = 0; c < cin; ++c)
                for (int o = 0; o < cm; ++o) {
                    const int oc = depthwise ? c * cm + o : o;
                    const int ic = depthwise ? 0 : c;
                    out[((static_cast<std::size_t>(oc) * in_per_group + ic) * kh + y) * kw + x] =
                        w.data[((static_cast<std::size_t>(y) * kw + x) * cin + c) * cm + o];
                }
    return out;
}

const TfjsAttr* TfjsNode::Find(const std::string& key) const {
    const auto it = attr.find(key);
    return it == attr.end() ? nullptr : &it->second;
}

std::string TfjsNode::String(const std::string& key, const std::string& fallback) const {
    const TfjsAttr* a = Find(key);
    return a ? a->s : fallback;
}

std::vector<std::int64_t> TfjsNode::Ints(const std::string& key) const {
    const TfjsAttr* a = Find(key);
    return a ? a->list_i : std::vector<std::int64_t>{};
}

const TfjsNode* TfjsGraph::FindNode(const std::string& name) const {
    for (const auto& n : nodes)
        if (n.name == name) return &n;
    return nullptr;
}

std::pair<std::string, int> SplitTensorName(const std::string& input) {
    const auto colon = input.rfind(':');
    if (colon != std::string::npos && colon + 1 < input.size() &&
        input.find_first_not_of("0123456789", colon + 1) == std::string::npos && input.size() - colon - 1 <= 9) {
        return {input.substr(0, colon), std::stoi(input.substr(colon + 1))};
    }
    return {input, 0};
}

std::map<std::string, Tensor> DecodeTfjsWeights(const std::string& manifest_group_json,
                                                const std::vector<std::uint8_t>& bytes,
                                                const std::string& what) {
    std::map<std::string, Tensor> out;
    json group;
    try {
        group = json::parse(manifest_group_json);
        if (!group.is_object() || !group.contains("weights") || !group["weights"].is_array())
            PERCEPT_THROW("{}: a weight manifest group needs a 'weights' list", what);
    } catch (const json::exception& e) {
        PERCEPT_THROW("{}: malformed weight manifest ({})", what, e.what());
    }
    try {
        return DecodeWeights(group, bytes, what);
    } catch (const json::exception& e) {
        PERCEPT_THROW("{}: malformed weight manifest ({})", what, e.what());
    }
}

namespace {
std::map<std::string, Tensor> DecodeWeights(const json& group, const std::vector<std::uint8_t>& bytes,
                                            const std::string& what) {
    std::map<std::string, Tensor> out;
    std::size_t offset = 0;
    for (const auto& w : group.at("weights")) {
        const std::string name = w.at("name").get<std::string>();
        std::vector<int> shape;
        std::int64_t elements = 1;
        for (const auto& d : w.at("shape")) {
            const auto v = d.get<std::int64_t>();
            if (v < 0 || v > limits::kMaxTensorElements || (elements *= std::max<std::int64_t>(v, 1)) > limits::kMaxTensorElements)
                PERCEPT_THROW("{}: weight '{}' has a shape of more than {} elements (or a negative dimension)", what,
                              name, limits::kMaxTensorElements);
            shape.push_back(static_cast<int>(v));
        }
        const std::string dtype = w.at("dtype").get<std::string>();
        const std::size_t n = Tensor::NumElements(shape);
        std::string stored = dtype;
        double scale = 1.0, min = 0.0;
        if (w.contains("quantization")) {
            const json& q = w["quantization"];
            stored = q.at("dtype").get<std::string>();
            if (stored == "uint8" || stored == "uint16") {
                scale = q.at("scale").get<double>();
                min = q.at("min").get<double>();
            }
        }
        std::size_t elem = 0;
        if (stored == "float32" || stored == "int32") elem = 4;
        else if (stored == "uint16" || stored == "float16") elem = 2;
        else if (stored == "uint8" || stored == "bool") elem = 1;
        else PERCEPT_THROW("{}: weight '{}' has dtype '{}', which percept cannot read", what, name, stored);
        if (dtype != "float32" && dtype != "int32" && dtype != "bool")
            PERCEPT_THROW("{}: weight '{}' has dtype '{}', which percept cannot read", what, name, dtype);
        if (offset + n * elem > bytes.size())
            PERCEPT_THROW("{}: the weight shards hold {} bytes, but weight '{}' ({} x {}) needs bytes "
                          "{}..{}: a shard is truncated or belongs to another model",
                          what, bytes.size(), name, ShapeText(shape), stored, offset, offset + n * elem);
        Tensor t(shape);  // allocated once the shards are known to hold it
        const std::uint8_t* p = bytes.data() + offset;
        for (std::size_t i = 0; i < n; ++i) {
            float v = 0.f;
            if (stored == "float32") {
                std::memcpy(&v, p + 4 * i, 4);
            } else if (stored == "int32") {
                std::int32_t k;
                std::memcpy(&k, p + 4 * i, 4);
                v = static_cast<float>(k);
            } else if (stored == "uint16") {
                std::uint16_t q;
                std::memcpy(&q, p + 2 * i, 2);
                v = static_cast<float>(min + scale * q);
            } else if (stored == "float16") {
                std::uint16_t h;
                std::memcpy(&h, p + 2 * i, 2);
                v = HalfToFloat(h);
            } else if (stored == "uint8") {
                v = static_cast<float>(min + scale * p[i]);
            } else {
                v = p[i] ? 1.f : 0.f;
            }
            t.data[i] = v;
        }
        offset += n * elem;
        out.emplace(name, std::move(t));
    }
    if (offset != bytes.size())
        PERCEPT_THROW("{}: the weight shards hold {} bytes but the manifest describes {}: the shards "
                      "do not belong to this model.json",
                      what, bytes.size(), offset);
    return out;
}
// The weights of every group of a weights manifest, read from the shards beside the file.
std::map<std::string, Tensor> ReadManifestGroups(const json& groups, const fs::path& dir, const std::string& what) {
    if (!groups.is_array()) PERCEPT_THROW("{}: the weights manifest must be a list of groups", what);
    std::map<std::string, Tensor> weights;
    for (const auto& group : groups) {
        std::vector<std::uint8_t> bytes;
        for (const auto& p : group.at("paths")) {
            // Shards lie beside the model: an absolute path or one climbing out with ".."
            // (/dev/zero, ../../etc/passwd) is refused.
            const fs::path rel(p.get<std::string>());
            if (rel.empty() || rel.is_absolute() || rel.has_root_name() ||
                std::any_of(rel.begin(), rel.end(), [](const fs::path& c) { return c == ".."; }))
                PERCEPT_THROW("{}: weight shard path '{}' is not a file beside the model", what, rel.string());
            const fs::path shard = dir / rel;
            if (!fs::exists(shard)) PERCEPT_THROW("{}: weight shard {} is missing", what, shard.string());
            RequireRegularFile(shard, "weight shard");
            if (fs::file_size(shard) > limits::kMaxModelFileBytes)
                PERCEPT_THROW("{}: weight shard {} is over {} MB", what, shard.string(), limits::kMaxModelFileBytes >> 20);
            const auto part = ReadAll(shard);
            bytes.insert(bytes.end(), part.begin(), part.end());
        }
        auto w = DecodeTfjsWeights(group.dump(), bytes, what);
        weights.merge(w);
    }
    return weights;
}

}  // namespace

TfjsGraph ReadTfjsGraph(const fs::path& model_json) {
    const std::string what = model_json.string();
    if (!fs::exists(model_json)) PERCEPT_THROW("model file {} does not exist", what);
    json j;
    try {
        std::ifstream in(model_json);
        j = json::parse(in);
    } catch (const json::exception& e) {
        PERCEPT_THROW("{} is not valid JSON ({}): a truncated download? fetch it again", what,
                      e.what());
    }
    TfjsGraph g;
    try {
        g.format = j.value("format", "");
        g.generated_by = j.value("generatedBy", "");
        g.converted_by = j.value("convertedBy", "");
        if (!j.contains("modelTopology") || !j["modelTopology"].contains("node"))
            PERCEPT_THROW("{} is not a TF.js graph model: it has no modelTopology.node (a Keras "
                          "layers model, or another kind of JSON?)",
                          what);
        for (const auto& n : j["modelTopology"]["node"]) {
            TfjsNode node;
            node.name = n.at("name").get<std::string>();
            node.op = n.at("op").get<std::string>();
            if (n.contains("input"))
                for (const auto& in : n["input"]) {
                    const auto s = in.get<std::string>();
                    if (!s.empty() && s[0] != '^') node.inputs.push_back(s);
                }
            if (n.contains("attr"))
                for (const auto& [k, v] : n["attr"].items()) {
                    try {
                        node.attr.emplace(k, ParseAttr(v));
                    } catch (const Error& e) {
                        PERCEPT_THROW("{}: node '{}', attribute '{}': {}", what, node.name, k, e.what());
                    }
                }
            g.nodes.push_back(std::move(node));
        }
        if (j.contains("signature")) {
            const json& sig = j["signature"];
            if (sig.contains("inputs"))
                for (const auto& [k, v] : sig["inputs"].items()) g.signature_inputs.push_back(k);
            if (sig.contains("outputs"))
                for (const auto& [k, v] : sig["outputs"].items()) g.signature_outputs.push_back(k);
        }
        if (!j.contains("weightsManifest"))
            PERCEPT_THROW("{} has no weightsManifest", what);
        g.weights = ReadManifestGroups(j["weightsManifest"], model_json.parent_path(), what);
    } catch (const json::exception& e) {
        PERCEPT_THROW("{}: malformed TF.js model ({})", what, e.what());
    }
    return g;
}

std::map<std::string, Tensor> ReadTfjsWeightsManifest(const fs::path& manifest_json) {
    const std::string what = manifest_json.string();
    if (!fs::exists(manifest_json)) PERCEPT_THROW("model file {} does not exist", what);
    RequireRegularFile(manifest_json, "weights manifest");
    if (fs::file_size(manifest_json) > limits::kMaxModelFileBytes)
        PERCEPT_THROW("{} is over {} MB: not a weights manifest", what, limits::kMaxModelFileBytes >> 20);
    json j;
    try {
        std::ifstream in(manifest_json);
        j = json::parse(in);
    } catch (const json::exception& e) {
        PERCEPT_THROW("{} is not valid JSON ({}): a truncated download? fetch it again", what, e.what());
    }
    try {
        return ReadManifestGroups(j, manifest_json.parent_path(), what);
    } catch (const json::exception& e) {
        PERCEPT_THROW("{}: malformed weights manifest ({})", what, e.what());
    }
}

}  // namespace percept::nn
