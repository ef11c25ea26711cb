// PLY reading and writing (vertex clouds).
#include "percept/core/Error.hpp"
#include "percept/core/Limits.hpp"
#include "percept/core/Files.hpp"
#include "percept/io/PointCloudIo.hpp"

#include <algorithm>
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

struct Header {
    Format format = Format::kAscii;
    std::vector<Element> elements;
    std::size_t data_start = 0;  // the first byte after end_header
};

// A "property" line after its keyword: a scalar ("float x") or a list ("list uchar int i").
Property ParseProperty(std::istringstream& ls, const std::string& name, int line_no) {
    Property p;
    std::string type;
    ls >> type;
    if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type >> p.name;
        int cs;
        bool cf, csg;
        if (!ScalarType(count_type, cs, cf, csg) || cf || !ScalarType(item_type, p.size, p.is_float, p.is_signed))
            PERCEPT_THROW("{}:{}: malformed list property", name, line_no);
        p.is_list = true;
        p.count_size = cs;
    } else {
        ls >> p.name;
        if (!ScalarType(type, p.size, p.is_float, p.is_signed))
            PERCEPT_THROW("{}:{}: unknown property type '{}'", name, line_no, type);
    }
    return p;
}

Header ReadHeader(const std::string& bytes, const std::string& name) {
    std::size_t pos = 0;
    auto next_line = [&]() {
        const std::size_t end = bytes.find('\n', pos);
        std::string line = bytes.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        pos = end == std::string::npos ? bytes.size() : end + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return line;
    };
    if (next_line() != "ply") PERCEPT_THROW("{}: not a PLY file (no 'ply' magic)", name);
    Header h;
    bool have_format = false, have_end = false;
    for (int line_no = 2; pos < bytes.size() && line_no < 1000; ++line_no) {
        std::istringstream ls(next_line());
        std::string key;
        ls >> key;
        if (key.empty() || key == "comment" || key == "obj_info") continue;
        if (key == "end_header") {
            have_end = true;
            break;
        }
        if (key == "format") {
            std::string f;
            ls >> f;
            if (f == "ascii") h.format = Format::kAscii;
            else if (f == "binary_little_endian") h.format = Format::kLittle;
            else if (f == "binary_big_endian") h.format = Format::kBig;
            else PERCEPT_THROW("{}:{}: unknown PLY format '{}'", name, line_no, f);
            have_format = true;
        } else if (key == "element") {
            Element e;
            long long count = -1;
            ls >> e.name >> count;
            if (!ls || count < 0) PERCEPT_THROW("{}:{}: malformed element line", name, line_no);
            e.count = static_cast<std::size_t>(count);
            h.elements.push_back(std::move(e));
        } else if (key == "property") {
            if (h.elements.empty()) PERCEPT_THROW("{}:{}: property before any element", name, line_no);
            h.elements.back().properties.push_back(ParseProperty(ls, name, line_no));
        } else {
            PERCEPT_THROW("{}:{}: unexpected PLY header line starting '{}'", name, line_no, key);
        }
    }
    if (!have_format || !have_end) PERCEPT_THROW("{}: incomplete PLY header", name);
    h.data_start = pos;
    return h;
}

// Reads the items of the data section one after the other, ASCII or binary; lists are skipped.
class DataReader {
public:
    DataReader(const std::string& bytes, std::size_t start, Format format, const std::string& name)
        : p_(bytes.data() + start), end_(bytes.data() + bytes.size()), format_(format), name_(name) {}

    std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }

    // Item i of element e into values (one per property; lists leave theirs unset).
    void Item(const Element& e, std::size_t i, std::vector<double>& values) {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
            const Property& prop = e.properties[k];
            if (format_ == Format::kAscii) {
                if (prop.is_list) {
                    const double c = Number(e, i);
                    for (long long j = 0; j < static_cast<long long>(c); ++j) Number(e, i);
                } else {
                    values[k] = Number(e, i);
                }
            } else if (prop.is_list) {
                if (end_ - p_ < prop.count_size) PERCEPT_THROW("{}: truncated data", name_);
                Property cp;
                cp.is_signed = false;
                const auto c = static_cast<std::size_t>(Decode(p_, cp, prop.count_size, big()));
                p_ += prop.count_size;
                if (left() < c * prop.size) PERCEPT_THROW("{}: truncated data", name_);
                p_ += c * prop.size;
            } else {
                if (end_ - p_ < prop.size)
                    PERCEPT_THROW("{}: truncated: element '{}' ends at item {} of {}", name_, e.name, i, e.count);
                values[k] = Decode(p_, prop, prop.size, big());
                p_ += prop.size;
            }
        }
    }

private:
    bool big() const { return format_ == Format::kBig; }

    // The next ASCII number.
    double Number(const Element& e, std::size_t i) {
        while (p_ < end_ && std::isspace(static_cast<unsigned char>(*p_))) ++p_;
        char* stop = nullptr;
        const std::string tok(p_, std::find_if(p_, end_, [](char c) { return std::isspace(static_cast<unsigned char>(c)); }));
        const double v = std::strtod(tok.c_str(), &stop);
        if (tok.empty() || stop != tok.c_str() + tok.size())
            PERCEPT_THROW("{}: truncated or malformed data in element '{}' item {}", name_, e.name, i);
        p_ += tok.size();
        return v;
    }

    const char* p_;
    const char* end_;
    Format format_;
    const std::string& name_;
};

// Where a vertex's coordinates and colour are among its properties (-1: absent).
struct VertexColumns {
    int x = -1, y = -1, z = -1, r = -1, g = -1, b = -1, intensity = -1;

    explicit VertexColumns(const Element& e) {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
            const std::string& n = e.properties[k].name;
            const int kk = static_cast<int>(k);
            if (n == "x") x = kk;
            else if (n == "y") y = kk;
            else if (n == "z") z = kk;
            else if (n == "red" || n == "diffuse_red") r = kk;
            else if (n == "green" || n == "diffuse_green") g = kk;
            else if (n == "blue" || n == "diffuse_blue") b = kk;
            else if (n == "intensity" || n == "scalar_intensity") intensity = kk;
        }
    }
    PointCloud::ColorKind Kind() const {
        return (r >= 0 && g >= 0 && b >= 0) ? PointCloud::ColorKind::kRgb
               : intensity >= 0             ? PointCloud::ColorKind::kIntensity
                                            : PointCloud::ColorKind::kNone;
    }
};

void StoreVertex(PointCloud& cloud, std::size_t i, const VertexColumns& col, const Element& e,
                 const std::vector<double>& values) {
    cloud.SetPoint(i, Eigen::Vector3f(float(values[col.x]), float(values[col.y]), float(values[col.z])));
    if (cloud.color_kind() == PointCloud::ColorKind::kRgb) {
        auto rgb = cloud.rgb();
        const int ids[3] = {col.r, col.g, col.b};
        for (int c = 0; c < 3; ++c) {
            double v = values[ids[c]];
            if (e.properties[ids[c]].is_float) v *= 255.0;  // float colors are in [0, 1]
            rgb[3 * i + c] = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
        }
    } else if (cloud.color_kind() == PointCloud::ColorKind::kIntensity) {
        cloud.intensity()[i] = static_cast<float>(values[col.intensity]);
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
    const std::string name = file.string();
    const Header header = ReadHeader(bytes, name);

    DataReader data(bytes, header.data_start, header.format, name);
    for (const Element& e : header.elements) {
        // Every item of an element with properties takes at least a byte (or a token): a count
        // beyond what is left is a truncated or lying header, not a loop of 1e18 empty items.
        if (e.count > 0 && e.properties.empty())
            PERCEPT_THROW("{}: element '{}' declares {} items but no properties", name, e.name, e.count);
        if (e.count > data.left())
            PERCEPT_THROW("{}: truncated: element '{}' declares {} items, {} bytes of data are left", name, e.name,
                          e.count, data.left());
        std::vector<double> values(e.properties.size());
        if (e.name != "vertex") {
            for (std::size_t i = 0; i < e.count; ++i) data.Item(e, i, values);
            continue;
        }
        const VertexColumns col(e);
        if (col.x < 0 || col.y < 0 || col.z < 0) PERCEPT_THROW("{}: vertices have no x, y and z", name);
        if (e.count > static_cast<std::size_t>(limits::kMaxCloudPoints))
            PERCEPT_THROW("{}: {} vertices, more than percept reads ({} M points)", name, e.count,
                          limits::kMaxCloudPoints / 1'000'000);
        PointCloud cloud(static_cast<int>(e.count), e.count == 0 ? 0 : 1, col.Kind());
        for (std::size_t i = 0; i < e.count; ++i) {
            data.Item(e, i, values);
            StoreVertex(cloud, i, col, e, values);
        }
        return cloud;  // later elements (faces) are not needed
    }
    PERCEPT_THROW("{}: the PLY file has no vertex element", name);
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
