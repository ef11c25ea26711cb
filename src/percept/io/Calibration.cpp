#include "percept/io/Calibration.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"
#include "percept/io/internal/Yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace percept::io {
namespace {

using internal::YamlMap;

constexpr const char* kFormat = "percept-network";
constexpr int kVersion = 1;

Intrinsics::Distortion ReadDistortion(const YamlMap& m, const std::string& key) {
    Intrinsics::Distortion d{};
    if (!m.Has(key)) return d;
    const std::vector<double> v = m.GetDoubles(key);
    if (!(v.empty() || v.size() == 4 || v.size() == 5 || v.size() == 8)) {
        m.Fail(key, fmt::format("expected 0, 4, 5 or 8 coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]]), "
                                "got {}", v.size()));
    }
    for (std::size_t i = 0; i < v.size(); ++i) d[i] = v[i];
    return d;
}

Intrinsics MakeIntrinsics(const YamlMap& m, long long w, long long h, double fx, double fy,
                          double cx, double cy, const Intrinsics::Distortion& d) {
    try {
        return Intrinsics(static_cast<int>(w), static_cast<int>(h), fx, fy, cx, cy, d);
    } catch (const Error& e) {
        m.Fail({}, e.what());
    }
}

Intrinsics ReadIntrinsicsMap(const YamlMap& m) {
    m.AllowOnly({"width", "height", "fx", "fy", "cx", "cy", "distortion"});
    return MakeIntrinsics(m, m.GetInt("width"), m.GetInt("height"), m.GetDouble("fx"),
                          m.GetDouble("fy"), m.GetDouble("cx"), m.GetDouble("cy"),
                          ReadDistortion(m, "distortion"));
}

Isometry3d ReadTransformMap(const YamlMap& m) {
    m.AllowOnly({"translation", "quaternion_xyzw", "matrix"});
    if (m.Has("matrix")) {
        if (m.Has("translation") || m.Has("quaternion_xyzw")) {
            m.Fail("matrix", "give either matrix or translation + quaternion_xyzw, not both");
        }
        const std::vector<double> v = m.GetDoubles("matrix", 16);
        Eigen::Matrix4d mat;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) mat(r, c) = v[4 * r + c];
        try {
            return TransformFromMatrix(mat, 1e-4);
        } catch (const Error& e) {
            m.Fail("matrix", e.what());
        }
    }
    const std::vector<double> t = m.GetDoubles("translation", 3);
    const std::vector<double> q = m.GetDoubles("quaternion_xyzw", 4);
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    if (!quat.coeffs().allFinite() || std::abs(quat.norm() - 1.0) > 1e-3) {
        m.Fail("quaternion_xyzw", fmt::format("must be a unit quaternion (norm {:.6f})", quat.norm()));
    }
    const Eigen::Vector3d tv(t[0], t[1], t[2]);
    if (!tv.allFinite()) m.Fail("translation", "must be finite");
    return MakeTransform(tv, quat);
}

CameraInfo ReadCamera(const YamlMap& m) {
    m.AllowOnly({"id", "sensor", "rate_hz", "streams", "depth_unit_m", "depth_intrinsics",
                 "color_intrinsics", "T_cam_color", "mount", "T_world_cam", "T_base_cam"});
    CameraInfo c;
    c.id = m.GetString("id");
    c.sensor = m.GetString("sensor", c.sensor);
    c.rate_hz = m.GetDouble("rate_hz", c.rate_hz);
    c.depth_unit_m = m.GetDouble("depth_unit_m", c.depth_unit_m);
    c.has_depth = c.has_color = c.has_ir = false;
    for (const std::string& s : m.GetStrings("streams")) {
        if (s == "depth") c.has_depth = true;
        else if (s == "color") c.has_color = true;
        else if (s == "ir") c.has_ir = true;
        else m.Fail("streams", fmt::format("unknown stream '{}' (use depth, color, ir)", s));
    }
    if (m.Has("depth_intrinsics")) c.depth = ReadIntrinsicsMap(m.GetMap("depth_intrinsics"));
    if (m.Has("color_intrinsics")) c.color = ReadIntrinsicsMap(m.GetMap("color_intrinsics"));
    if (m.Has("T_cam_color")) c.T_cam_color = ReadTransformMap(m.GetMap("T_cam_color"));
    const std::string mount = m.GetString("mount", "fixed");
    if (mount == "fixed") {
        c.mount = Mount::kFixed;
        if (m.Has("T_base_cam")) m.Fail("T_base_cam", "only for mount: robot (use T_world_cam)");
        c.T_world_cam = ReadTransformMap(m.GetMap("T_world_cam"));
    } else if (mount == "robot") {
        c.mount = Mount::kRobot;
        if (m.Has("T_world_cam")) m.Fail("T_world_cam", "not for mount: robot (use T_base_cam)");
        c.T_world_cam = ReadTransformMap(m.GetMap("T_base_cam"));
    } else {
        m.Fail("mount", fmt::format("must be fixed or robot, got '{}'", mount));
    }
    try {
        c.Validate();
    } catch (const Error& e) {
        m.Fail({}, e.what());
    }
    return c;
}

NetworkInfo ReadNetwork(const YAML::Node& root, const std::string& source) {
    const YamlMap m(root, source, "");
    m.AllowOnly({"format", "version", "name", "cameras"});
    const std::string format = m.GetString("format");
    if (format != kFormat) {
        m.Fail("format", fmt::format("expected '{}', got '{}'", kFormat, format));
    }
    const long long version = m.GetInt("version");
    if (version != kVersion) {
        m.Fail("version", fmt::format("this percept reads version {}, the file is version {}",
                                      kVersion, version));
    }
    NetworkInfo net;
    net.name = m.GetString("name", "");
    for (const YamlMap& cam : m.GetMaps("cameras")) net.cameras.push_back(ReadCamera(cam));
    if (net.cameras.empty()) m.Fail("cameras", "the network has no camera");
    for (std::size_t i = 0; i < net.cameras.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
            if (net.cameras[i].id == net.cameras[j].id) {
                m.Fail("cameras", fmt::format("camera id '{}' appears twice", net.cameras[i].id));
            }
        }
    }
    return net;
}

std::string Num(double v) { return fmt::format("{}", v); }

void EmitIntrinsics(YAML::Emitter& out, const Intrinsics& k) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "width" << YAML::Value << k.width();
    out << YAML::Key << "height" << YAML::Value << k.height();
    out << YAML::Key << "fx" << YAML::Value << Num(k.fx());
    out << YAML::Key << "fy" << YAML::Value << Num(k.fy());
    out << YAML::Key << "cx" << YAML::Value << Num(k.cx());
    out << YAML::Key << "cy" << YAML::Value << Num(k.cy());
    if (k.HasDistortion()) {
        const auto& d = k.distortion();
        const bool rational = d[5] != 0 || d[6] != 0 || d[7] != 0;
        out << YAML::Key << "distortion" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (int i = 0; i < (rational ? 8 : 5); ++i) out << Num(d[i]);
        out << YAML::EndSeq;
    }
    out << YAML::EndMap;
}

void EmitTransform(YAML::Emitter& out, const Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d t = T.translation();
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "translation" << YAML::Value << YAML::Flow << YAML::BeginSeq << Num(t.x())
        << Num(t.y()) << Num(t.z()) << YAML::EndSeq;
    out << YAML::Key << "quaternion_xyzw" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << Num(q.x()) << Num(q.y()) << Num(q.z()) << Num(q.w()) << YAML::EndSeq;
    out << YAML::EndMap;
}

// The text between <tag> and the next </tag> (plain search, linear time: std::regex recursed
// once per character and overflowed the stack on a large or unclosed section).
std::optional<std::string> XmlElement(const std::string& text, const std::string& tag) {
    const std::string open = "<" + tag + ">", close = "</" + tag + ">";
    const auto begin = text.find(open);
    if (begin == std::string::npos) return std::nullopt;
    const auto end = text.find(close, begin + open.size());
    if (end == std::string::npos) return std::nullopt;
    return text.substr(begin + open.size(), end - begin - open.size());
}

// Extracts <tag>number</tag> inside `text`: the whole element must be one number.
std::optional<double> XmlNumber(const std::string& text, const std::string& tag) {
    const auto e = XmlElement(text, tag);
    if (!e) return std::nullopt;
    std::istringstream in(*e);
    double v;
    std::string rest;
    if (!(in >> v) || (in >> rest)) return std::nullopt;
    return v;
}

Intrinsics ReadPclGrabberXml(const std::filesystem::path& file, ExpectedSize size,
                             const std::string& section) {
    if (section != "depth" && section != "rgb")
        PERCEPT_THROW("the PCL grabber XML section must be 'depth' or 'rgb', not '{}'", section.substr(0, 40));
    RequireRegularFile(file, "intrinsics file");
    std::ifstream in(file);
    if (!in) PERCEPT_THROW("{}: cannot open the file", file.string());
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    const auto sm = XmlElement(text, section);
    if (!sm) {
        PERCEPT_THROW("{}: no closed <{}> section (expected a PCL grabber intrinsics XML)", file.string(),
                      section);
    }
    const std::string& body = *sm;
    const char* tags[] = {"focal_length_x", "focal_length_y", "principal_point_x",
                          "principal_point_y"};
    double v[4];
    for (int i = 0; i < 4; ++i) {
        const auto x = XmlNumber(body, tags[i]);
        if (!x) PERCEPT_THROW("{}: <{}> has no numeric <{}>", file.string(), section, tags[i]);
        v[i] = *x;
    }
    if (size.width <= 0 || size.height <= 0) {
        PERCEPT_THROW("{}: a PCL grabber XML has no image size; give it (e.g. from the image)",
                      file.string());
    }
    try {
        return Intrinsics(size.width, size.height, v[0], v[1], v[2], v[3]);
    } catch (const Error& e) {
        PERCEPT_THROW("{}: {}", file.string(), e.what());
    }
}

Intrinsics ReadRosCameraInfo(const YamlMap& m) {
    m.AllowOnly({"header", "frame_id", "image_width", "image_height", "width", "height",
                 "camera_name", "distortion_model", "D", "K", "R", "P", "camera_matrix",
                 "distortion_coefficients", "rectification_matrix", "projection_matrix",
                 "binning_x", "binning_y", "roi"});
    const long long w = m.Has("width") ? m.GetInt("width") : m.GetInt("image_width");
    const long long h = m.Has("height") ? m.GetInt("height") : m.GetInt("image_height");
    std::vector<double> k;
    if (m.Has("K")) {
        k = m.GetDoubles("K", 9);
    } else {
        const YamlMap cm = m.GetMap("camera_matrix");
        k = cm.GetDoubles("data", 9);
    }
    Intrinsics::Distortion d{};
    std::vector<double> dv;
    if (m.Has("D")) dv = m.GetDoubles("D");
    else if (m.Has("distortion_coefficients")) dv = m.GetMap("distortion_coefficients").GetDoubles("data");
    const std::string model = m.GetString("distortion_model", "plumb_bob");
    if (model != "plumb_bob" && model != "rational_polynomial") {
        m.Fail("distortion_model",
               fmt::format("'{}' is not supported (plumb_bob or rational_polynomial)", model));
    }
    if (dv.size() > 8) m.Fail("D", fmt::format("at most 8 coefficients, got {}", dv.size()));
    for (std::size_t i = 0; i < dv.size(); ++i) d[i] = dv[i];
    if (k[1] != 0.0) m.Fail("K", "a skewed camera matrix (K[0][1] != 0) is not supported");
    return MakeIntrinsics(m, w, h, k[0], k[4], k[2], k[5], d);
}

}  // namespace

NetworkInfo ParseNetworkYaml(const std::string& text, const std::string& source) {
    return ReadNetwork(internal::LoadYamlString(text, source), source);
}

NetworkInfo ReadNetworkYaml(const std::filesystem::path& file) {
    return ReadNetwork(internal::LoadYamlFile(file), file.string());
}

std::string NetworkToYaml(const NetworkInfo& net) {
    net.Validate();
    YAML::Emitter out;
    out << YAML::BeginMap;
    out << YAML::Key << "format" << YAML::Value << kFormat;
    out << YAML::Key << "version" << YAML::Value << kVersion;
    out << YAML::Key << "name" << YAML::Value << net.name;
    out << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
    for (const CameraInfo& c : net.cameras) {
        out << YAML::BeginMap;
        out << YAML::Key << "id" << YAML::Value << c.id;
        out << YAML::Key << "sensor" << YAML::Value << c.sensor;
        out << YAML::Key << "rate_hz" << YAML::Value << Num(c.rate_hz);
        out << YAML::Key << "streams" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        if (c.has_depth) out << "depth";
        if (c.has_color) out << "color";
        if (c.has_ir) out << "ir";
        out << YAML::EndSeq;
        out << YAML::Key << "depth_unit_m" << YAML::Value << Num(c.depth_unit_m);
        if (c.depth) {
            out << YAML::Key << "depth_intrinsics" << YAML::Value;
            EmitIntrinsics(out, *c.depth);
        }
        if (c.color) {
            out << YAML::Key << "color_intrinsics" << YAML::Value;
            EmitIntrinsics(out, *c.color);
        }
        if (!c.T_cam_color.isApprox(Isometry3d::Identity())) {
            out << YAML::Key << "T_cam_color" << YAML::Value;
            EmitTransform(out, c.T_cam_color);
        }
        out << YAML::Key << "mount" << YAML::Value << (c.mount == Mount::kFixed ? "fixed" : "robot");
        out << YAML::Key << (c.mount == Mount::kFixed ? "T_world_cam" : "T_base_cam")
            << YAML::Value;
        EmitTransform(out, c.T_world_cam);
        out << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
    return std::string(out.c_str()) + "\n";
}

void WriteNetworkYaml(const std::filesystem::path& file, const NetworkInfo& network) {
    const std::string text = NetworkToYaml(network);
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) PERCEPT_THROW("{}: cannot write the network file", file.string());
}

Intrinsics ReadIntrinsics(const std::filesystem::path& file, ExpectedSize size,
                          const std::string& section) {
    if (file.extension() == ".xml") return ReadPclGrabberXml(file, size, section);
    const YamlMap m(internal::LoadYamlFile(file), file.string(), "");
    Intrinsics k = (m.Has("K") || m.Has("camera_matrix")) ? ReadRosCameraInfo(m)
                                                           : ReadIntrinsicsMap(m);
    if ((size.width > 0 && k.width() != size.width) ||
        (size.height > 0 && k.height() != size.height)) {
        PERCEPT_THROW("{}: intrinsics are for {}x{} images, the image is {}x{}", file.string(),
                      k.width(), k.height(), size.width, size.height);
    }
    return k;
}

void WriteIntrinsics(const std::filesystem::path& file, const Intrinsics& k) {
    YAML::Emitter out;
    EmitIntrinsics(out, k);
    std::ofstream f(file, std::ios::binary | std::ios::trunc);
    f << out.c_str() << "\n";
    if (!f) PERCEPT_THROW("{}: cannot write the intrinsics file", file.string());
}

}  // namespace percept::io
