#pragma once
// Reference outputs made by tools/tfjs-reference/reference.js (TF.js pure-JS CPU backend) and the
// synthetic input they were made from.

#include "percept/nn/Tensor.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace percept::test {

/// Must match syntheticInput() in tools/tfjs-reference/reference.js.
inline nn::Tensor SyntheticInput(int h, int w, int c) {
    nn::Tensor t({1, h, w, c});
    std::size_t i = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < c; ++k) {
                const int v = (x * x * 3 + y * y * 5 + x * y * 7 + k * 61 + ((x >> 4) ^ (y >> 3)) * 37) % 256;
                t.data[i++] = static_cast<float>(v / 127.5 - 1.0);
            }
    return t;
}

/// The same integers as SyntheticInput, unscaled (0..255): the input of models that take the
/// image's integers (MoveNet). Must match syntheticInput(..., asInt) in reference.js.
inline nn::Tensor SyntheticImageInput(int h, int w, int c) {
    nn::Tensor t = SyntheticInput(h, w, c);
    for (float& v : t.data) v = static_cast<float>(std::lround((v + 1.0) * 127.5));
    return t;
}

struct ReferenceNode {
    std::string name;
    std::vector<int> shape;
    double sum = 0, max_abs = 0;
    std::vector<std::pair<std::size_t, double>> samples;
};

struct Reference {
    std::vector<int> input;  // NHWC
    std::vector<ReferenceNode> nodes;
};

inline Reference LoadReference(const std::filesystem::path& file) {
    std::ifstream in(file);
    const auto j = nlohmann::json::parse(in);
    Reference r;
    r.input = j.at("input").get<std::vector<int>>();
    for (const auto& n : j.at("nodes")) {
        ReferenceNode node;
        node.name = n.at("name").get<std::string>();
        node.shape = n.at("shape").get<std::vector<int>>();
        node.sum = n.at("sum").get<double>();
        node.max_abs = n.at("max_abs").get<double>();
        for (const auto& s : n.at("samples"))
            node.samples.emplace_back(s[0].get<std::size_t>(), s[1].get<double>());
        r.nodes.push_back(std::move(node));
    }
    return r;
}

}  // namespace percept::test
