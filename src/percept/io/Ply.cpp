// PLY reading and writing (vertex clouds).
#include "percept/core/Error.hpp"
#include "percept/core/Limits.hpp"
#include "percept/core/Files.hpp"
#include "percept/io/PointCloudIo.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace percept::io {

namespace fs = std::filesystem;

namespace {

enum class Format { kAscii, kLittle, kBig };

struct Property {
    std::string name;
    int size = 4;         // bytes of the value (or of the list items)
    bool is_float = false;
    bool is_signed = false;
    bool is_list = false;
    int count_size = 1;   // bytes of a list's count
};

struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Property> properties;
};

bool ScalarType(const std::string& t, int& size, bool& is_float, bool& is_signed) {
    struct T { const char* a; const char* b; int size; bool f; bool s; };
    static const T types[] = {{"char", "int8", 1, false, true},     {"uchar", "uint8", 1, false, false},
                              {"short", "int16", 2, false, true},   {"ushort", "uint16", 2, false, false},
                              {"int", "int32", 4, false, true},     {"uint", "uint32", 4, false, false},
                              {"float", "float32", 4, true, true},  {"double", "float64", 8, true, true}};
    for (const T& x : types) {
        if (t == x.a || t == x.b) {
            size = x.size;
            is_float = x.f;
            is_signed = x.s;
            return true;
        }
    }
    return false;
}

double Decode(const char* p, const Property& prop, int size, bool big_endian) {
    char b[8];
    std::memcpy(b, p, size);
    if (big_endian) std::reverse(b, b + size);
    if (prop.is_float) {
        if (size == 4) { float v; std::memcpy(&v, b, 4); return v; }
        double v; std::memcpy(&v, b, 8); return v;
    }
    switch (size) {
        case 1: return prop.is_signed ? double(std::int8_t(b[0])) : double(std::uint8_t(b[0]));
        case 2: { std::uint16_t u; std::memcpy(&u, b, 2); return prop.is_signed ? double(std::int16_t(u)) : double(u); }
        default: { std::uint32_t u; std::memcpy(&u, b, 4); return prop.is_signed ? double(std::int32_t(u)) : double(u); }
    }
}

}  // namespace

PointCloud ReadPly(const fs::path& file) {
    RequireRegularFile(file, "cloud file");
    std::ifstream in(file, std::ios::binary);
    if (!in) PERCEPT_THROW("{}: cannot open the file", file.string());
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();

    std::size_t pos = 0;
    auto next_line = [&]() {
        const std::size_t end = bytes.find('\n', pos);
        std::string line = bytes.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        pos = end == std::string::npos ? bytes.size() : end + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return line;
    };
    if (next_line() != "ply") PERCEPT_THROW("{}: not a PLY file (no 'ply' magic)", file.string());
    Format format = Format::kAscii;
    bool have_format = false, have_end = false;
    std::vector<Element> elements;
    for (int line_no = 2; pos < bytes.size() && line_no < 1000; ++line_no) {
        std::istringstream ls(next_line());
        std::string key;
        ls >> key;
        if (key.empty() || key == "comment" || key == "obj_info") continue;
        if (key == "end_header") { have_end = true; break; }
        if (key == "format") {
            std::string f;
            ls >> f;
            if (f == "ascii") format = Format::kAscii;
            else if (f == "binary_little_endian") format = Format::kLittle;
            else if (f == "binary_big_endian") format = Format::kBig;
            else PERCEPT_THROW("{}:{}: unknown PLY format '{}'", file.string(), line_no, f);
            have_format = true;
        } else if (key == "element") {
            Element e;
            long long count = -1;
            ls >> e.name >> count;
            if (!ls || count < 0) PERCEPT_THROW("{}:{}: malformed element line", file.string(), line_no);
            e.count = static_cast<std::size_t>(count);
            elements.push_back(std::move(e));
        } else if (key == "property") {
            if (elements.empty()) PERCEPT_THROW("{}:{}: property before any element", file.string(), line_no);
            Property p;
            std::string type;
            ls >> type;
            if (type == "list") {
                std::string count_type, item_type;
                ls >> count_type >> item_type >> p.name;
                int cs; bool cf, csg;
                if (!ScalarType(count_type, cs, cf, csg) || cf || !ScalarType(item_type, p.size, p.is_float, p.is_signed)) {
                    PERCEPT_THROW("{}:{}: malformed list property", file.string(), line_no);
                }
                p.is_list = true;
                p.count_size = cs;
            } else {
                ls >> p.name;
                if (!ScalarType(type, p.size, p.is_float, p.is_signed)) {
                    PERCEPT_THROW("{}:{}: unknown property type '{}'", file.string(), line_no, type);
                }
            }
            elements.back().properties.push_back(p);
        } else {
            PERCEPT_THROW("{}:{}: unexpected PLY header line starting '{}'", file.string(), line_no, key);
        }
    }
    if (!have_format || !have_end) PERCEPT_THROW("{}: incomplete PLY header", file.string());

    PointCloud cloud;
    const char* p = bytes.data() + pos;
    const char* end = bytes.data() + bytes.size();
    const bool big = format == Format::kBig;
    bool found_vertex = false;
    for (const Element& e : elements) {
        const bool is_vertex = e.name == "vertex";
        // Every item of an element with properties takes at least a byte (or a token): a count
        // beyond what is left is a truncated or lying header, not a loop of 1e18 empty items.
        if (e.count > 0 && e.properties.empty())
            PERCEPT_THROW("{}: element '{}' declares {} items but no properties", file.string(), e.name, e.count);
        if (e.count > static_cast<std::size_t>(end - p))
            PERCEPT_THROW("{}: truncated: element '{}' declares {} items, {} bytes of data are left", file.string(),
                          e.name, e.count, end - p);
        int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1, ii = -1;
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
            const std::string& n = e.properties[k].name;
            const int kk = static_cast<int>(k);
            if (n == "x") ix = kk;
            else if (n == "y") iy = kk;
            else if (n == "z") iz = kk;
            else if (n == "red" || n == "diffuse_red") ir = kk;
            else if (n == "green" || n == "diffuse_green") ig = kk;
            else if (n == "blue" || n == "diffuse_blue") ib = kk;
            else if (n == "intensity" || n == "scalar_intensity") ii = kk;
        }
        if (is_vertex) {
            if (ix < 0 || iy < 0 || iz < 0) PERCEPT_THROW("{}: vertices have no x, y and z", file.string());
            if (e.count > static_cast<std::size_t>(end - p)) {
                PERCEPT_THROW("{}: truncated: {} vertices declared, {} bytes of data", file.string(),
                              e.count, end - p);
            }
            if (e.count > static_cast<std::size_t>(limits::kMaxCloudPoints))
                PERCEPT_THROW("{}: {} vertices, more than percept reads ({} M points)", file.string(), e.count,
                              limits::kMaxCloudPoints / 1'000'000);
            const auto kind = (ir >= 0 && ig >= 0 && ib >= 0) ? PointCloud::ColorKind::kRgb
                              : ii >= 0                      ? PointCloud::ColorKind::kIntensity
                                                             : PointCloud::ColorKind::kNone;
            cloud = PointCloud(static_cast<int>(e.count), e.count == 0 ? 0 : 1, kind);
            found_vertex = true;
        }
        std::vector<double> values(e.properties.size());
        for (std::size_t i = 0; i < e.count; ++i) {
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const Property& prop = e.properties[k];
                if (format == Format::kAscii) {
                    auto read_number = [&]() {
                        while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
                        char* stop = nullptr;
                        const std::string tok(p, std::find_if(p, end, [](char c) { return std::isspace(static_cast<unsigned char>(c)); }));
                        const double v = std::strtod(tok.c_str(), &stop);
                        if (tok.empty() || stop != tok.c_str() + tok.size()) {
                            PERCEPT_THROW("{}: truncated or malformed data in element '{}' item {}",
                                          file.string(), e.name, i);
                        }
                        p += tok.size();
                        return v;
                    };
                    if (prop.is_list) {
                        const double c = read_number();
                        for (long long j = 0; j < static_cast<long long>(c); ++j) read_number();
                    } else {
                        values[k] = read_number();
                    }
                } else {
                    if (prop.is_list) {
                        if (end - p < prop.count_size) PERCEPT_THROW("{}: truncated data", file.string());
                        Property cp;
                        cp.is_signed = false;
                        const auto c = static_cast<std::size_t>(Decode(p, cp, prop.count_size, big));
                        p += prop.count_size;
                        if (static_cast<std::size_t>(end - p) < c * prop.size) PERCEPT_THROW("{}: truncated data", file.string());
                        p += c * prop.size;
                    } else {
                        if (end - p < prop.size) {
                            PERCEPT_THROW("{}: truncated: element '{}' ends at item {} of {}",
                                          file.string(), e.name, i, e.count);
                        }
                        values[k] = Decode(p, prop, prop.size, big);
                        p += prop.size;
                    }
                }
            }
            if (is_vertex) {
                cloud.SetPoint(i, Eigen::Vector3f(float(values[ix]), float(values[iy]), float(values[iz])));
                if (cloud.color_kind() == PointCloud::ColorKind::kRgb) {
                    auto rgb = cloud.rgb();
                    const int ids[3] = {ir, ig, ib};
                    for (int c = 0; c < 3; ++c) {
                        const Property& cp = e.properties[ids[c]];
                        double v = values[ids[c]];
                        if (cp.is_float) v *= 255.0;  // float colors are in [0, 1]
                        rgb[3 * i + c] = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
                    }
                } else if (cloud.color_kind() == PointCloud::ColorKind::kIntensity) {
                    cloud.intensity()[i] = static_cast<float>(values[ii]);
                }
            }
        }
        if (is_vertex) break;  // later elements (faces) are not needed
    }
    if (!found_vertex) PERCEPT_THROW("{}: the PLY file has no vertex element", file.string());
    return cloud;
}

void WritePly(const fs::path& file, const PointCloud& cloud, CloudEncoding encoding) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out) PERCEPT_THROW("{}: cannot create the file", file.string());
    const auto kind = cloud.color_kind();
    const bool ascii = encoding == CloudEncoding::kAscii;
    const std::size_t n = cloud.CountValid();
    out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
        << "comment written by percept\nelement vertex " << n << "\n"
        << "property float x\nproperty float y\nproperty float z\n";
    if (kind == PointCloud::ColorKind::kRgb) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (kind == PointCloud::ColorKind::kIntensity) out << "property float intensity\n";
    out << "end_header\n";
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes little endian");
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!cloud.IsValid(i)) continue;
        const float xyz[3] = {cloud.x()[i], cloud.y()[i], cloud.z()[i]};
        if (ascii) {
            out << fmt::format("{} {} {}", xyz[0], xyz[1], xyz[2]);
            if (kind == PointCloud::ColorKind::kRgb)
                out << fmt::format(" {} {} {}", cloud.rgb()[3 * i], cloud.rgb()[3 * i + 1], cloud.rgb()[3 * i + 2]);
            if (kind == PointCloud::ColorKind::kIntensity) out << fmt::format(" {}", cloud.intensity()[i]);
            out << '\n';
        } else {
            out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
            if (kind == PointCloud::ColorKind::kRgb) out.write(reinterpret_cast<const char*>(&cloud.rgb()[3 * i]), 3);
            if (kind == PointCloud::ColorKind::kIntensity) out.write(reinterpret_cast<const char*>(&cloud.intensity()[i]), 4);
        }
    }
    if (!out) PERCEPT_THROW("{}: cannot write the cloud", file.string());
}

}  // namespace percept::io
