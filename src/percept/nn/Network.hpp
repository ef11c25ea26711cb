#pragma once
/// A CNN ready to run: a TF.js graph model imported into OpenCV's DNN module.
///
/// Tensors go in and come out in TensorFlow's NHWC layout, named as in the model (node names,
/// with or without ":0"), so results compare directly with a TF.js run of the same model.

#include "percept/nn/Tensor.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace percept::nn {

struct TfjsGraph;

struct NetworkConfig {
    /// OpenCV's thread count (cv::setNumThreads), which is process-wide: it applies to every
    /// network and every OpenCV call of the process, not to this network alone. 0 keeps the
    /// current setting (OpenCV's default: all cores). Networks loaded with different non-zero
    /// counts leave the last one in force, with a warning.
    int threads = 0;
    /// Import only what these tensors need (node names, ":0" optional): a model whose
    /// post-processing uses ops percept does not import (MoveNet's decoding) is cut at its
    /// output heads, which percept decodes itself. Empty: the whole model.
    std::vector<std::string> outputs;
};

class Network {
public:
    /// Imports model.json and its weight shards. Throws percept::Error naming the file and the
    /// problem: malformed JSON, a missing or wrong-sized shard, an op percept does not support
    /// (named, with the node), an output in config.outputs that the model does not have.
    static Network FromTfjs(const std::filesystem::path& model_json, const NetworkConfig& config = {});
    /// The same from a graph already read (`what` names it in errors): a caller that looks
    /// into the graph first (MoveNet finds its heads by name) reads the file once.
    static Network FromTfjsGraph(const TfjsGraph& graph, const std::string& what, const NetworkConfig& config = {});

    Network(Network&&) noexcept;
    Network& operator=(Network&&) noexcept;
    ~Network();

    /// The input's NHWC shape from the model (-1 where the model leaves a dimension free).
    const std::vector<int>& InputShape() const;
    /// The tensors nothing else consumes, in model order (e.g. PoseNet's four heads).
    const std::vector<std::string>& Outputs() const;
    /// Every computing node of the model (Const and Placeholder excluded), in model order.
    const std::vector<std::string>& Nodes() const;

    /// Runs the network on one NHWC float input (batch 1) and returns the named tensors, NHWC.
    /// Throws percept::Error on a wrong input shape or an unknown name.
    std::vector<Tensor> Forward(const Tensor& input, const std::vector<std::string>& names);
    /// The same with the input given as planar NCHW floats of shape {1, C, H, W}: skips one
    /// transpose when the caller prepares the input itself.
    std::vector<Tensor> ForwardNchw(const Tensor& input_nchw, const std::vector<std::string>& names);

private:
    struct Impl;
    explicit Network(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::nn
