// TF.js graph → cv::dnn::Net. Each supported TensorFlow op becomes one or two OpenCV DNN layers
// (convolutions carry their fused bias; fused activations follow as their own layer, which
// OpenCV fuses back at setup). Tensors inside the net are NCHW; NHWC constants and axes are
// translated here.
#include "percept/nn/Network.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/nn/TfjsGraph.hpp"

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <algorithm>
#include <map>
#include <mutex>
#include <set>

namespace percept::nn {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSupported =
    "Placeholder, Const, Identity, Conv2D, _FusedConv2D, DepthwiseConv2dNative, "
    "FusedDepthwiseConv2dNative, BiasAdd, Add, AddV2, Sub, Mul, Maximum, Relu, Relu6, LeakyRelu, "
    "Elu, Sigmoid, Tanh, Prelu, ConcatV2, ResizeBilinear, ResizeNearestNeighbor (constant size, or "
    "Keras UpSampling2D's shape x factor), MaxPool, AvgPool, Cast (to float)";

struct Ref {
    int layer = 0;
    int output = 0;
};

// NHWC axis -> NCHW axis, for 4-D image tensors.
int AxisToNchw(int axis) {
    if (axis < 0) axis += 4;
    static const int kMap[4] = {0, 2, 3, 1};
    return (axis >= 0 && axis < 4) ? kMap[axis] : axis;
}

class Builder {
public:
    Builder(const TfjsGraph& g, const std::string& what) : g_(g), what_(what) {}

    void Build(cv::dnn::Net& net, std::vector<int>& input_shape, std::vector<std::string>& outputs,
               std::vector<std::string>& nodes, std::map<std::string, std::string>& layer_of,
               const std::vector<std::string>& wanted) {
        net_ = &net;
        const std::set<std::string> needed = Needed(wanted);
        std::set<std::string> consumed;
        bool have_input = false;
        for (const TfjsNode& n : g_.nodes) {
            if (!wanted.empty() && !needed.count(n.name)) continue;
            for (std::size_t i = 0; i < n.inputs.size(); ++i)
                if (!IsResize(n) || i == 0) consumed.insert(SplitTensorName(n.inputs[i]).first);
            if (n.op == "Const") continue;
            if (n.op == "Placeholder") {
                if (have_input)
                    PERCEPT_THROW("{}: the model has more than one input (node '{}'); percept runs "
                                  "single-input models", what_, n.name);
                have_input = true;
                for (auto d : n.Ints("shape")) input_shape.push_back(static_cast<int>(d));
                input_name_ = n.name;
                refs_[n.name] = Ref{0, 0};
                net.setInputsNames({n.name});
                continue;
            }
            Add(n);
            nodes.push_back(n.name);
        }
        if (!have_input) PERCEPT_THROW("{}: the model has no Placeholder input", what_);
        if (!wanted.empty()) {
            for (const auto& w : wanted) outputs.push_back(SplitTensorName(w).first);
        } else {
            for (const auto& name : nodes)
                if (!consumed.count(name)) outputs.push_back(name);
        }
        for (const auto& [node, ref] : refs_)
            if (ref.layer != 0) layer_of[node] = net.getLayerNames()[ref.layer - 1];
    }

private:
    static bool IsResize(const TfjsNode& n) { return n.op == "ResizeBilinear" || n.op == "ResizeNearestNeighbor"; }

    // The nodes the wanted tensors depend on (a resize's size input excluded: it is read as a
    // constant or a shape pattern, never computed). Empty when all are wanted.
    std::set<std::string> Needed(const std::vector<std::string>& wanted) const {
        std::set<std::string> needed;
        std::vector<std::string> todo;
        for (const auto& w : wanted) {
            const std::string name = SplitTensorName(w).first;
            if (!g_.FindNode(name)) PERCEPT_THROW("{}: the model has no node '{}' to import up to", what_, name);
            todo.push_back(name);
        }
        while (!todo.empty()) {
            const std::string name = todo.back();
            todo.pop_back();
            if (!needed.insert(name).second) continue;
            const TfjsNode* n = g_.FindNode(name);
            if (!n) continue;  // a weight without a node
            for (std::size_t i = 0; i < n->inputs.size(); ++i)
                if (!IsResize(*n) || i == 0) todo.push_back(SplitTensorName(n->inputs[i]).first);
        }
        return needed;
    }

    // A resize's output size: a constant [height, width], or Keras UpSampling2D's
    // Mul(StridedSlice(Shape(x), [1], [3]), [fy, fx]) of its own input x: zoom factors.
    bool ResizeSize(const TfjsNode& n, cv::dnn::LayerParams& lp) const {
        if (n.inputs.size() < 2) return false;
        if (const Tensor* size = Const(n.inputs[1])) {
            if (size->size() != 2) return false;
            lp.set("height", static_cast<int>(size->data[0]));
            lp.set("width", static_cast<int>(size->data[1]));
            return true;
        }
        const TfjsNode* mul = g_.FindNode(SplitTensorName(n.inputs[1]).first);
        if (!mul || mul->op != "Mul" || mul->inputs.size() != 2) return false;
        const Tensor* factor = Const(mul->inputs[1]);
        const TfjsNode* slice = g_.FindNode(SplitTensorName(mul->inputs[0]).first);
        if (!factor || factor->size() != 2 || !slice || slice->op != "StridedSlice" || slice->inputs.size() != 4)
            return false;
        const Tensor* begin = Const(slice->inputs[1]);
        const Tensor* end = Const(slice->inputs[2]);
        const TfjsNode* shape = g_.FindNode(SplitTensorName(slice->inputs[0]).first);
        if (!begin || !end || begin->size() != 1 || end->size() != 1 || begin->data[0] != 1 || end->data[0] != 3 ||
            !shape || shape->op != "Shape" || shape->inputs.size() != 1 ||
            SplitTensorName(shape->inputs[0]).first != SplitTensorName(n.inputs[0]).first)
            return false;
        lp.set("zoom_factor_y", static_cast<int>(factor->data[0]));
        lp.set("zoom_factor_x", static_cast<int>(factor->data[1]));
        return true;
    }

    [[noreturn]] void Fail(const TfjsNode& n, const std::string& why) const {
        PERCEPT_THROW("{}: node '{}' (op {}): {}", what_, n.name, n.op, why);
    }

    const Tensor* Const(const std::string& input) const {
        const auto name = SplitTensorName(input).first;
        const auto it = g_.weights.find(name);
        return it == g_.weights.end() ? nullptr : &it->second;
    }

    Ref Input(const TfjsNode& n, std::size_t i) const {
        if (i >= n.inputs.size()) Fail(n, fmt::format("expects at least {} inputs", i + 1));
        const auto [name, index] = SplitTensorName(n.inputs[i]);
        const auto it = refs_.find(name);
        if (it == refs_.end()) {
            if (Const(n.inputs[i])) Fail(n, fmt::format("input {} is a constant where percept "
                                                        "needs a computed tensor", i));
            Fail(n, fmt::format("input '{}' is not defined before this node", n.inputs[i]));
        }
        return Ref{it->second.layer, it->second.output + index};
    }

    int AddLayer(const std::string& name, const std::string& type, cv::dnn::LayerParams& lp,
                 const std::vector<Ref>& inputs) {
        lp.name = name;
        lp.type = type;
        const int id = net_->addLayer(name, type, lp);
        for (std::size_t i = 0; i < inputs.size(); ++i)
            net_->connect(inputs[i].layer, inputs[i].output, id, static_cast<int>(i));
        return id;
    }

    void SetPadding(const TfjsNode& n, cv::dnn::LayerParams& lp) const {
        const std::string pad = n.String("padding", "VALID");
        if (pad != "SAME" && pad != "VALID")
            Fail(n, fmt::format("padding '{}' is not supported (SAME or VALID)", pad));
        lp.set("pad_mode", pad);  // OpenCV's SAME pads like TF: the extra row/column at the end
    }

    void SetStrides(const TfjsNode& n, cv::dnn::LayerParams& lp, const char* key = "strides") const {
        const auto s = n.Ints(key);
        lp.set("stride_h", s.size() == 4 ? static_cast<int>(s[1]) : 1);
        lp.set("stride_w", s.size() == 4 ? static_cast<int>(s[2]) : 1);
    }

    // Activation as its own layer after `id`; returns the layer to refer to.
    int Activation(const TfjsNode& n, const std::string& act, int id, const std::string& name,
                   std::size_t prelu_input) {
        cv::dnn::LayerParams lp;
        if (act == "Relu") return AddLayer(name, "ReLU", lp, {{id, 0}});
        if (act == "Relu6") {
            lp.set("min_value", 0.f);
            lp.set("max_value", 6.f);
            return AddLayer(name, "ReLU6", lp, {{id, 0}});
        }
        if (act == "LeakyRelu") {
            const TfjsAttr* a = n.Find("leakyrelu_alpha");
            if (!a) a = n.Find("alpha");
            lp.set("negative_slope", static_cast<float>(a && a->f ? *a->f : 0.2));
            return AddLayer(name, "ReLU", lp, {{id, 0}});
        }
        if (act == "Elu") return AddLayer(name, "ELU", lp, {{id, 0}});
        if (act == "Sigmoid") return AddLayer(name, "Sigmoid", lp, {{id, 0}});
        if (act == "Tanh") return AddLayer(name, "TanH", lp, {{id, 0}});
        if (act == "Prelu") {
            const Tensor* alpha = prelu_input < n.inputs.size() ? Const(n.inputs[prelu_input]) : nullptr;
            if (!alpha) Fail(n, "Prelu needs a constant alpha");
            lp.blobs.push_back(cv::Mat(1, static_cast<int>(alpha->size()), CV_32F,
                                       const_cast<float*>(alpha->data.data())).clone());
            return AddLayer(name, "PReLU", lp, {{id, 0}});
        }
        Fail(n, fmt::format("fused activation '{}' is not supported", act));
    }

    void Conv(const TfjsNode& n, bool depthwise) {
        const Tensor* w = n.inputs.size() > 1 ? Const(n.inputs[1]) : nullptr;
        if (!w || w->shape.size() != 4) Fail(n, "the filter must be a constant of rank 4");
        const int kh = w->shape[0], kw = w->shape[1], cin = w->shape[2], cm = w->shape[3];
        const int cout = depthwise ? cin * cm : cm;
        if (n.String("data_format", "NHWC") != "NHWC") Fail(n, "only NHWC data_format is supported");
        std::vector<std::string> fused;
        if (const TfjsAttr* f = n.Find("fused_ops")) fused = f->list_s;
        cv::dnn::LayerParams lp;
        lp.set("kernel_h", kh);
        lp.set("kernel_w", kw);
        lp.set("num_output", cout);
        lp.set("group", depthwise ? cin : 1);
        SetStrides(n, lp);
        SetPadding(n, lp);
        const auto dil = n.Ints("dilations");
        lp.set("dilation_h", dil.size() == 4 ? static_cast<int>(dil[1]) : 1);
        lp.set("dilation_w", dil.size() == 4 ? static_cast<int>(dil[2]) : 1);
        const std::vector<float> oihw = FilterToOihw(*w, depthwise);
        cv::Mat weights({cout, depthwise ? 1 : cin, kh, kw}, CV_32F);
        std::copy(oihw.begin(), oihw.end(), weights.ptr<float>());
        lp.blobs.push_back(weights);
        std::size_t next_input = 2;
        std::size_t act_begin = 0;
        if (!fused.empty() && fused[0] == "BiasAdd") {
            const Tensor* b = n.inputs.size() > 2 ? Const(n.inputs[2]) : nullptr;
            if (!b || static_cast<int>(b->size()) != cout)
                Fail(n, fmt::format("the bias must be a constant of {} values", cout));
            lp.blobs.push_back(cv::Mat(1, cout, CV_32F, const_cast<float*>(b->data.data())).clone());
            lp.set("bias_term", true);
            next_input = 3;
            act_begin = 1;
        } else {
            lp.set("bias_term", false);
        }
        if (fused.size() > act_begin + 1) Fail(n, "more than one fused activation");
        const std::string conv_name = fused.size() > act_begin ? n.name + "/conv" : n.name;
        int id = AddLayer(conv_name, "Convolution", lp, {Input(n, 0)});
        if (fused.size() > act_begin) id = Activation(n, fused[act_begin], id, n.name, next_input);
        refs_[n.name] = Ref{id, 0};
    }

    // Add/Mul/Sub/Maximum with two computed tensors, or a computed tensor and a constant.
    void Binary(const TfjsNode& n) {
        if (n.inputs.size() != 2) Fail(n, "expects two inputs");
        const Tensor* c0 = refs_.count(SplitTensorName(n.inputs[0]).first) ? nullptr : Const(n.inputs[0]);
        const Tensor* c1 = refs_.count(SplitTensorName(n.inputs[1]).first) ? nullptr : Const(n.inputs[1]);
        cv::dnn::LayerParams lp;
        const std::string& op = n.op;
        if (!c0 && !c1) {
            if (op == "Add" || op == "AddV2" || op == "BiasAdd") lp.set("operation", "sum");
            else if (op == "Mul") lp.set("operation", "prod");
            else if (op == "Maximum") lp.set("operation", "max");
            else if (op == "Sub") {
                lp.set("operation", "sum");
                lp.set("coeff", cv::dnn::DictValue::arrayReal(std::vector<float>{1.f, -1.f}.data(), 2));
            } else Fail(n, "unsupported binary op");
            refs_[n.name] = Ref{AddLayer(n.name, "Eltwise", lp, {Input(n, 0), Input(n, 1)}), 0};
            return;
        }
        if (c0 && c1) Fail(n, "both inputs are constants (fold them before conversion)");
        const bool const_first = c0 != nullptr;
        const Tensor& k = c0 ? *c0 : *c1;
        const Ref x = Input(n, const_first ? 1 : 0);
        if (op == "Sub" && const_first) Fail(n, "constant minus tensor is not supported");
        if (k.size() == 1) {
            const float v = k.data[0];
            lp.set("power", 1.f);
            if (op == "Mul") lp.set("scale", v), lp.set("shift", 0.f);
            else if (op == "Sub") lp.set("scale", 1.f), lp.set("shift", -v);
            else if (op == "Add" || op == "AddV2" || op == "BiasAdd") lp.set("scale", 1.f), lp.set("shift", v);
            else Fail(n, "only Add, Sub and Mul take a scalar constant");
            refs_[n.name] = Ref{AddLayer(n.name, "Power", lp, {x}), 0};
            return;
        }
        // A per-channel vector ([C] or [1,1,1,C]) over the last (channel) axis.
        for (std::size_t i = 0; i + 1 < k.shape.size(); ++i)
            if (k.shape[i] != 1) Fail(n, fmt::format("constant of shape {} is not per-channel", k.ShapeString()));
        const int c = static_cast<int>(k.size());
        cv::Mat v(1, c, CV_32F, const_cast<float*>(k.data.data()));
        if (op == "Mul") {
            lp.blobs.push_back(v.clone());
            lp.set("bias_term", false);
        } else if (op == "Add" || op == "AddV2" || op == "BiasAdd" || op == "Sub") {
            lp.blobs.push_back(cv::Mat::ones(1, c, CV_32F));
            lp.blobs.push_back(op == "Sub" ? cv::Mat(-v) : v.clone());
            lp.set("bias_term", true);
        } else {
            Fail(n, "only Add, Sub and Mul take a per-channel constant");
        }
        lp.set("axis", 1);
        refs_[n.name] = Ref{AddLayer(n.name, "Scale", lp, {x}), 0};
    }

    void Add(const TfjsNode& n) {
        const std::string& op = n.op;
        if (op == "Identity") {
            refs_[n.name] = Input(n, 0);
            return;
        }
        if (op == "Cast") {  // percept feeds floats; a cast to float (from the int32 image) is the identity
            const TfjsAttr* dst = n.Find("DstT");
            if (!dst || dst->type != "DT_FLOAT") Fail(n, "only casts to float are supported");
            refs_[n.name] = Input(n, 0);
            return;
        }
        if (op == "_FusedConv2D" || op == "Conv2D") return Conv(n, false);
        if (op == "FusedDepthwiseConv2dNative" || op == "DepthwiseConv2dNative") return Conv(n, true);
        if (op == "BiasAdd" || op == "Add" || op == "AddV2" || op == "Sub" || op == "Mul" || op == "Maximum")
            return Binary(n);
        if (op == "Relu" || op == "Relu6" || op == "LeakyRelu" || op == "Elu" || op == "Sigmoid" ||
            op == "Tanh" || op == "Prelu") {
            const Ref in = Input(n, 0);
            if (in.output != 0) Fail(n, "activation of a secondary output is not supported");
            // Activation() connects to output 0 of `in.layer`.
            refs_[n.name] = Ref{Activation(n, op, in.layer, n.name, 1), 0};
            return;
        }
        if (op == "ConcatV2") {
            if (n.inputs.size() < 2) Fail(n, "expects tensors and an axis");
            const Tensor* axis = Const(n.inputs.back());
            if (!axis || axis->size() != 1) Fail(n, "the axis must be a scalar constant");
            cv::dnn::LayerParams lp;
            lp.set("axis", AxisToNchw(static_cast<int>(axis->data[0])));
            std::vector<Ref> ins;
            for (std::size_t i = 0; i + 1 < n.inputs.size(); ++i) ins.push_back(Input(n, i));
            refs_[n.name] = Ref{AddLayer(n.name, "Concat", lp, ins), 0};
            return;
        }
        if (op == "ResizeBilinear" || op == "ResizeNearestNeighbor") {
            cv::dnn::LayerParams lp;
            if (!ResizeSize(n, lp))
                Fail(n, "the size must be a constant [height, width] or the input's shape times constant factors");
            lp.set("interpolation", op == "ResizeBilinear" ? "bilinear" : "nearest");
            const TfjsAttr* ac = n.Find("align_corners");
            const TfjsAttr* hp = n.Find("half_pixel_centers");
            lp.set("align_corners", ac && ac->b && *ac->b);
            lp.set("half_pixel_centers", hp && hp->b && *hp->b);
            refs_[n.name] = Ref{AddLayer(n.name, "Resize", lp, {Input(n, 0)}), 0};
            return;
        }
        if (op == "MaxPool" || op == "AvgPool") {
            const auto k = n.Ints("ksize");
            if (k.size() != 4) Fail(n, "ksize must have 4 values");
            cv::dnn::LayerParams lp;
            lp.set("pool", op == "MaxPool" ? "max" : "ave");
            lp.set("kernel_h", static_cast<int>(k[1]));
            lp.set("kernel_w", static_cast<int>(k[2]));
            SetStrides(n, lp);
            SetPadding(n, lp);
            lp.set("ave_pool_padded_area", false);  // TF averages over the valid cells only
            refs_[n.name] = Ref{AddLayer(n.name, "Pooling", lp, {Input(n, 0)}), 0};
            return;
        }
        Fail(n, fmt::format("op '{}' is not supported by percept's TF.js importer (supported: {})", op,
                            kSupported));
    }

    const TfjsGraph& g_;
    std::string what_;
    cv::dnn::Net* net_ = nullptr;
    std::string input_name_;
    std::map<std::string, Ref> refs_;
};

Tensor FromNchw(const cv::Mat& m) {
    Tensor t;
    if (m.dims == 4) {
        const int n = m.size[0], c = m.size[1], h = m.size[2], w = m.size[3];
        t = Tensor({n, h, w, c});
        const float* src = m.ptr<float>();
        for (int b = 0; b < n; ++b)
            for (int ch = 0; ch < c; ++ch)
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)
                        t.data[((static_cast<std::size_t>(b) * h + y) * w + x) * c + ch] =
                            src[((static_cast<std::size_t>(b) * c + ch) * h + y) * w + x];
        return t;
    }
    std::vector<int> shape(m.size.p, m.size.p + m.dims);
    t = Tensor(shape);
    std::copy(m.ptr<float>(), m.ptr<float>() + t.size(), t.data.begin());
    return t;
}

}  // namespace

struct Network::Impl {
    cv::dnn::Net net;
    std::vector<int> input_shape;
    std::vector<std::string> outputs;
    std::vector<std::string> nodes;
    std::map<std::string, std::string> layer_of;  // node name -> name of its last layer
    std::string what;
};

Network::Network(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Network::Network(Network&&) noexcept = default;
Network& Network::operator=(Network&&) noexcept = default;
Network::~Network() = default;

Network Network::FromTfjs(const fs::path& model_json, const NetworkConfig& config) {
    return FromTfjsGraph(ReadTfjsGraph(model_json), model_json.string(), config);
}

Network Network::FromTfjsGraph(const TfjsGraph& graph, const std::string& what, const NetworkConfig& config) {
    if (graph.format != "graph-model")
        PERCEPT_THROW("{} is a TF.js '{}' model; percept imports graph models (format 'graph-model')",
                      what, graph.format);
    auto impl = std::make_unique<Impl>();
    impl->what = what;
    Builder(graph, impl->what)
        .Build(impl->net, impl->input_shape, impl->outputs, impl->nodes, impl->layer_of, config.outputs);
    impl->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    impl->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    if (config.threads > 0) {
        static std::mutex m;
        static int requested = 0;  // the last non-zero count a network asked for
        std::lock_guard lock(m);
        if (requested > 0 && requested != config.threads)
            log::Warn("{}: OpenCV's thread count is process-wide: {} threads replace the {} another network asked for",
                      what, config.threads, requested);
        requested = config.threads;
        cv::setNumThreads(config.threads);
    }
    return Network(std::move(impl));
}

const std::vector<int>& Network::InputShape() const { return impl_->input_shape; }
const std::vector<std::string>& Network::Outputs() const { return impl_->outputs; }
const std::vector<std::string>& Network::Nodes() const { return impl_->nodes; }

std::vector<Tensor> Network::ForwardNchw(const Tensor& input, const std::vector<std::string>& names) {
    PERCEPT_ENSURE(input.shape.size() == 4 && input.shape[0] == 1,
                   "{}: the input must be one NCHW image, got shape {}", impl_->what, input.ShapeString());
    // Height and width may differ from the model's (these models are fully convolutional);
    // the channels may not.
    const auto& want = impl_->input_shape;
    if (want.size() == 4)
        PERCEPT_ENSURE(want[3] < 0 || want[3] == input.shape[1],
                       "{}: the model takes NHWC input {}x{}x{}x{} ({} channels), got NCHW {}",
                       impl_->what, want[0], want[1], want[2], want[3], want[3], input.ShapeString());
    std::vector<cv::String> layers;
    for (const auto& name : names) {
        const auto it = impl_->layer_of.find(SplitTensorName(name).first);
        if (it == impl_->layer_of.end())
            PERCEPT_THROW("{}: the model has no tensor named '{}'", impl_->what, name);
        layers.push_back(it->second);
    }
    cv::Mat blob({input.shape[0], input.shape[1], input.shape[2], input.shape[3]}, CV_32F,
                 const_cast<float*>(input.data.data()));
    impl_->net.setInput(blob);
    std::vector<cv::Mat> outs;
    impl_->net.forward(outs, layers);
    std::vector<Tensor> result;
    result.reserve(outs.size());
    for (const auto& m : outs) result.push_back(FromNchw(m));
    return result;
}

std::vector<Tensor> Network::Forward(const Tensor& input, const std::vector<std::string>& names) {
    PERCEPT_ENSURE(input.shape.size() == 4 && input.shape[0] == 1,
                   "{}: the input must be one NHWC image, got shape {}", impl_->what, input.ShapeString());
    const int h = input.shape[1], w = input.shape[2], c = input.shape[3];
    Tensor nchw({1, c, h, w});
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int ch = 0; ch < c; ++ch)
                nchw.data[(static_cast<std::size_t>(ch) * h + y) * w + x] =
                    input.data[(static_cast<std::size_t>(y) * w + x) * c + ch];
    return ForwardNchw(nchw, names);
}

}  // namespace percept::nn
