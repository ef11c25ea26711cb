// PCD reading and writing (the Point Cloud Library's format, v0.7).
#include "percept/core/Error.hpp"
#include "percept/core/Limits.hpp"
#include "percept/core/Files.hpp"
#include "percept/io/PointCloudIo.hpp"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace percept::io {

namespace fs = std::filesystem;

namespace {

struct Field {
    std::string name;
    int size = 4;
    char type = 'F';
    int count = 1;
    std::size_t offset = 0;  // byte offset within a point (binary layout)
};

struct PcdHeader {
    std::vector<Field> fields;
    long long width = -1, height = -1, points = -1;
    std::string data;
    std::size_t point_size = 0;
    std::size_t data_offset = 0;
};

std::string ReadAll(const fs::path& file) {
    RequireRegularFile(file, "cloud file");
    std::ifstream in(file, std::ios::binary);
    if (!in) PERCEPT_THROW("{}: cannot open the file", file.string());
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::vector<std::string> Tokens(const std::string& line) {
    std::istringstream ss(line);
    std::vector<std::string> out;
    std::string t;
    while (ss >> t) out.push_back(t);
    return out;
}

long long ParseCount(const fs::path& file, int line_no, const std::string& what,
                     const std::string& text) {
    try {
        std::size_t used = 0;
        const long long v = std::stoll(text, &used);
        if (used == text.size() && v >= 0) return v;
    } catch (const std::exception&) {
    }
    PERCEPT_THROW("{}:{}: {} must be a non-negative integer, got '{}'", file.string(), line_no,
                  what, text);
}

// The largest COUNT of a field: PCL's longest descriptors (SHOT colour, 1344 values) fit many
// times over; a point of several such fields stays under a few MB.
constexpr long long kMaxFieldCount = 1 << 16;

PcdHeader ParseHeader(const fs::path& file, const std::string& bytes) {
    PcdHeader h;
    std::size_t pos = 0;
    int line_no = 0;
    std::vector<std::string> sizes, types, counts;
    while (pos < bytes.size()) {
        const std::size_t end = bytes.find('\n', pos);
        const std::string line = bytes.substr(pos, end == std::string::npos ? std::string::npos
                                                                             : end - pos);
        pos = end == std::string::npos ? bytes.size() : end + 1;
        ++line_no;
        if (line_no > 64) break;
        const auto tok = Tokens(line);
        if (tok.empty() || tok[0][0] == '#') continue;
        const std::string& key = tok[0];
        const std::vector<std::string> rest(tok.begin() + 1, tok.end());
        if (key == "VERSION" || key == "VIEWPOINT") continue;
        if (key == "FIELDS" || key == "COLUMNS") {
            for (const auto& n : rest) h.fields.push_back({n});
        } else if (key == "SIZE") sizes = rest;
        else if (key == "TYPE") types = rest;
        else if (key == "COUNT") counts = rest;
        else if (key == "WIDTH" && rest.size() == 1) h.width = ParseCount(file, line_no, "WIDTH", rest[0]);
        else if (key == "HEIGHT" && rest.size() == 1) h.height = ParseCount(file, line_no, "HEIGHT", rest[0]);
        else if (key == "POINTS" && rest.size() == 1) h.points = ParseCount(file, line_no, "POINTS", rest[0]);
        else if (key == "DATA" && rest.size() == 1) {
            h.data = rest[0];
            h.data_offset = pos;
            break;
        } else {
            PERCEPT_THROW("{}:{}: unexpected PCD header line '{}'", file.string(), line_no, line);
        }
    }
    if (h.data.empty()) PERCEPT_THROW("{}: not a PCD file (no DATA line in the header)", file.string());
    if (h.fields.empty()) PERCEPT_THROW("{}: the PCD header has no FIELDS", file.string());
    if (sizes.size() != h.fields.size() || types.size() != h.fields.size() ||
        (!counts.empty() && counts.size() != h.fields.size())) {
        PERCEPT_THROW("{}: FIELDS, SIZE, TYPE and COUNT have different lengths", file.string());
    }
    if (h.width < 0) PERCEPT_THROW("{}: the PCD header has no WIDTH", file.string());
    if (h.height < 0) h.height = 1;
    constexpr long long kMaxSide = 1 << 26;
    if (h.width > kMaxSide || h.height > kMaxSide || h.width * h.height > (1LL << 31)) {
        PERCEPT_THROW("{}: the header declares an implausibly large cloud ({} x {})",
                      file.string(), h.width, h.height);
    }
    if (h.points < 0) h.points = h.width * h.height;
    if (h.points != h.width * h.height) {
        PERCEPT_THROW("{}: POINTS {} differs from WIDTH x HEIGHT = {}", file.string(), h.points,
                      h.width * h.height);
    }
    for (std::size_t i = 0; i < h.fields.size(); ++i) {
        Field& f = h.fields[i];
        // Counted before the casts: a SIZE or COUNT beyond int wrapped (COUNT 666666666666661 became
        // a count of billions of ascii tokens to allocate).
        const long long size = ParseCount(file, 0, "SIZE", sizes[i]);
        const long long count = counts.empty() ? 1 : ParseCount(file, 0, "COUNT", counts[i]);
        if (size > 8 || count > kMaxFieldCount)
            PERCEPT_THROW("{}: field '{}' has SIZE {} COUNT {}: percept reads at most SIZE 8 and COUNT {}",
                          file.string(), h.fields[i].name, size, count, kMaxFieldCount);
        f.size = static_cast<int>(size);
        f.type = types[i].size() == 1 ? types[i][0] : '?';
        f.count = static_cast<int>(count);
        const bool ok = (f.type == 'F' && (f.size == 4 || f.size == 8)) ||
                        ((f.type == 'I' || f.type == 'U') &&
                         (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8));
        if (!ok || f.count < 1) {
            PERCEPT_THROW("{}: field '{}' has an unsupported TYPE {} SIZE {} COUNT {}",
                          file.string(), f.name, types[i], f.size, f.count);
        }
        f.offset = h.point_size;
        h.point_size += static_cast<std::size_t>(f.size) * f.count;
    }
    if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
        PERCEPT_THROW("{}: unknown DATA encoding '{}'", file.string(), h.data);
    }
    return h;
}

double ReadValue(const char* p, char type, int size) {
    switch (type) {
        case 'F':
            if (size == 4) { float v; std::memcpy(&v, p, 4); return v; }
            else { double v; std::memcpy(&v, p, 8); return v; }
        case 'I':
            switch (size) {
                case 1: { std::int8_t v; std::memcpy(&v, p, 1); return v; }
                case 2: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
                case 4: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
                default: { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
            }
        default:
            switch (size) {
                case 1: { std::uint8_t v; std::memcpy(&v, p, 1); return v; }
                case 2: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
                case 4: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
                default: { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
            }
    }
}

// LZF decompression (the format PCL's binary_compressed uses). Returns false on corrupt input.
bool LzfDecompress(const std::uint8_t* in, std::size_t in_len, std::uint8_t* out,
                   std::size_t out_len) {
    std::size_t ip = 0, op = 0;
    while (ip < in_len) {
        const unsigned ctrl = in[ip++];
        if (ctrl < 32) {
            const std::size_t len = ctrl + 1;
            if (ip + len > in_len || op + len > out_len) return false;
            std::memcpy(out + op, in + ip, len);
            ip += len;
            op += len;
        } else {
            std::size_t len = ctrl >> 5;
            if (len == 7) {
                if (ip >= in_len) return false;
                len += in[ip++];
            }
            if (ip >= in_len) return false;
            const std::size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
            len += 2;
            if (back > op || op + len > out_len) return false;
            for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];
        }
    }
    return op == out_len;
}

struct Roles {
    int x = -1, y = -1, z = -1, intensity = -1, rgb = -1;
};

Roles FindRoles(const PcdHeader& h) {
    Roles r;
    for (std::size_t i = 0; i < h.fields.size(); ++i) {
        const std::string& n = h.fields[i].name;
        const int idx = static_cast<int>(i);
        if (n == "x") r.x = idx;
        else if (n == "y") r.y = idx;
        else if (n == "z") r.z = idx;
        else if (n == "intensity") r.intensity = idx;
        else if (n == "rgb" || n == "rgba") r.rgb = idx;
    }
    return r;
}

void SetRgb(PointCloud& cloud, std::size_t i, std::uint32_t packed) {
    auto rgb = cloud.rgb();
    rgb[3 * i + 0] = static_cast<std::uint8_t>((packed >> 16) & 0xff);
    rgb[3 * i + 1] = static_cast<std::uint8_t>((packed >> 8) & 0xff);
    rgb[3 * i + 2] = static_cast<std::uint8_t>(packed & 0xff);
}

std::uint32_t PackedRgb(const char* p, const Field& f) {
    if (f.size != 4) return 0;
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

// The checks made before the cloud is allocated: the point count against the limit and
// against the bytes present (binary: exact, only whitespace may follow; ascii: one byte a value
// at least; binary_compressed: sizes LZF can reach).
void CheckDataSize(const fs::path& file, const std::string& bytes, const PcdHeader& h) {
    const auto n = static_cast<std::size_t>(h.points);
    const std::size_t remaining = bytes.size() - h.data_offset;
    if (n > static_cast<std::size_t>(limits::kMaxCloudPoints) || n > (std::size_t{1} << 31) / h.point_size) {
        PERCEPT_THROW("{}: the header declares {} x {} points, more than percept reads ({} M points)", file.string(),
                      h.width, h.height, limits::kMaxCloudPoints / 1'000'000);
    }
    if (h.data == "binary_compressed" && remaining >= 8) {
        std::uint32_t csize, usize;
        std::memcpy(&csize, bytes.data() + h.data_offset, 4);
        std::memcpy(&usize, bytes.data() + h.data_offset + 4, 4);
        if (std::uint64_t{usize} > std::uint64_t{csize} * limits::kMaxLzfExpansion + 64)
            PERCEPT_THROW("{}: corrupt compressed data ({} bytes cannot expand to {})", file.string(), csize, usize);
    }
    if (h.data == "binary" && remaining < n * h.point_size) {
        PERCEPT_THROW("{}: truncated: {} points of {} bytes need {} bytes, the file has {}",
                      file.string(), n, h.point_size, n * h.point_size, remaining);
    }
    if (h.data == "binary" && remaining > n * h.point_size) {
        // Trailing whitespace is tolerated; anything else means the header does not describe
        // the data (an ascii payload under DATA binary was read as floats).
        const char* tail = bytes.data() + h.data_offset + n * h.point_size;
        const char* end = bytes.data() + bytes.size();
        if (std::any_of(tail, end, [](char c) { return !std::isspace(static_cast<unsigned char>(c)); }))
            PERCEPT_THROW("{}: DATA binary, but {} bytes follow the {} points of {} bytes: the data is not what the "
                          "header says (an ascii payload?)",
                          file.string(), end - tail, n, h.point_size);
    }
    std::size_t tokens = 0;
    for (const Field& f : h.fields) tokens += static_cast<std::size_t>(f.count);
    if (h.data == "ascii" && remaining / tokens < n) {
        PERCEPT_THROW("{}: truncated: {} points of {} values declared, {} bytes of data", file.string(), n, tokens,
                      remaining);
    }
}

// DATA binary (point after point) and binary_compressed (LZF, each field for all points).
void ReadBinaryPoints(const fs::path& file, const std::string& bytes, const PcdHeader& h, const Roles& r,
                      PointCloud& cloud) {
    const auto n = static_cast<std::size_t>(h.points);
    const std::size_t remaining = bytes.size() - h.data_offset;
    auto xs = cloud.x(), ys = cloud.y(), zs = cloud.z();
    std::vector<std::uint8_t> soa;
    const char* base = bytes.data() + h.data_offset;
    const bool compressed = h.data == "binary_compressed";
    if (compressed) {
        if (remaining < 8) PERCEPT_THROW("{}: truncated compressed data", file.string());
        std::uint32_t csize, usize;
        std::memcpy(&csize, base, 4);
        std::memcpy(&usize, base + 4, 4);
        if (usize != n * h.point_size || csize > remaining - 8) {
            PERCEPT_THROW("{}: corrupt compressed data (sizes {} / {}, expected {} bytes)",
                          file.string(), csize, usize, n * h.point_size);
        }
        soa.resize(usize);
        if (usize > 0 && !LzfDecompress(reinterpret_cast<const std::uint8_t*>(base + 8), csize, soa.data(), usize))
            PERCEPT_THROW("{}: corrupt compressed data (LZF)", file.string());
    }
    // Where the value of field f (its first element) of point i is.
    auto at = [&](int f, std::size_t i) -> const char* {
        const Field& fd = h.fields[f];
        if (!compressed) return base + i * h.point_size + fd.offset;
        return reinterpret_cast<const char*>(soa.data()) + fd.offset * n +
               i * static_cast<std::size_t>(fd.size) * fd.count;
    };
    auto value = [&](int f, std::size_t i) { return ReadValue(at(f, i), h.fields[f].type, h.fields[f].size); };
    for (std::size_t i = 0; i < n; ++i) {
        xs[i] = static_cast<float>(value(r.x, i));
        ys[i] = static_cast<float>(value(r.y, i));
        zs[i] = static_cast<float>(value(r.z, i));
        if (r.rgb >= 0) SetRgb(cloud, i, PackedRgb(at(r.rgb, i), h.fields[r.rgb]));
        else if (r.intensity >= 0) cloud.intensity()[i] = static_cast<float>(value(r.intensity, i));
    }
}

// DATA ascii: one point per line, COUNT values per field.
void ReadAsciiPoints(const fs::path& file, const std::string& bytes, const PcdHeader& h, const Roles& r,
                     PointCloud& cloud) {
    const auto n = static_cast<std::size_t>(h.points);
    if (n == 0) return;  // nothing to read, nothing to allocate for
    auto xs = cloud.x(), ys = cloud.y(), zs = cloud.z();
    std::vector<std::size_t> first_token(h.fields.size());
    std::size_t tokens_per_point = 0;
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
        first_token[f] = tokens_per_point;
        tokens_per_point += h.fields[f].count;
    }
    const char* p = bytes.data() + h.data_offset;
    const char* end = bytes.data() + bytes.size();
    std::vector<std::string> tok(tokens_per_point);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t t = 0; t < tokens_per_point; ++t) {
            while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
            const char* s = p;
            while (p < end && !std::isspace(static_cast<unsigned char>(*p))) ++p;
            if (s == p) PERCEPT_THROW("{}: truncated: {} points declared, data ends in point {}", file.string(), n, i);
            tok[t].assign(s, p);
        }
        auto value = [&](int f) {
            const std::string& s = tok[first_token[f]];
            char* stop = nullptr;
            const double v = std::strtod(s.c_str(), &stop);
            if (stop != s.c_str() + s.size())
                PERCEPT_THROW("{}: point {}: '{}' is not a number (field {})", file.string(), i, s, h.fields[f].name);
            return v;
        };
        xs[i] = static_cast<float>(value(r.x));
        ys[i] = static_cast<float>(value(r.y));
        zs[i] = static_cast<float>(value(r.z));
        if (r.rgb >= 0) {
            const std::string& s = tok[first_token[r.rgb]];
            std::uint32_t packed = 0;
            if (s.find_first_of(".eEn") == std::string::npos) {
                packed = static_cast<std::uint32_t>(std::strtoull(s.c_str(), nullptr, 10));
            } else {  // a packed float printed as a float
                const float fv = static_cast<float>(value(r.rgb));
                std::memcpy(&packed, &fv, 4);
            }
            SetRgb(cloud, i, packed);
        } else if (r.intensity >= 0) {
            cloud.intensity()[i] = static_cast<float>(value(r.intensity));
        }
    }
}

}  // namespace

PointCloud ReadPcd(const fs::path& file) {
    const std::string bytes = ReadAll(file);
    const PcdHeader h = ParseHeader(file, bytes);
    const Roles r = FindRoles(h);
    if (r.x < 0 || r.y < 0 || r.z < 0) PERCEPT_THROW("{}: the cloud has no x, y and z fields", file.string());
    CheckDataSize(file, bytes, h);
    const auto kind = r.rgb >= 0         ? PointCloud::ColorKind::kRgb
                      : r.intensity >= 0 ? PointCloud::ColorKind::kIntensity
                                         : PointCloud::ColorKind::kNone;
    PointCloud cloud(static_cast<int>(h.width), static_cast<int>(h.height), kind);
    if (h.data == "ascii") ReadAsciiPoints(file, bytes, h, r, cloud);
    else ReadBinaryPoints(file, bytes, h, r, cloud);
    return cloud;
}

void WritePcd(const fs::path& file, const PointCloud& cloud, CloudEncoding encoding) {
    const auto kind = cloud.color_kind();
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out) PERCEPT_THROW("{}: cannot create the file", file.string());
    const bool ascii = encoding == CloudEncoding::kAscii;
    std::string fields = "x y z", sizes = "4 4 4", types = "F F F", counts = "1 1 1";
    if (kind == PointCloud::ColorKind::kIntensity) {
        fields += " intensity"; sizes += " 4"; types += " F"; counts += " 1";
    } else if (kind == PointCloud::ColorKind::kRgb) {
        fields += " rgb"; sizes += " 4"; types += " U"; counts += " 1";  // as PCL 1.13 writes it
    }
    const int w = cloud.height() == 0 ? 0 : cloud.width();
    const int h = cloud.height() == 0 ? 1 : cloud.height();
    out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
        << "FIELDS " << fields << "\nSIZE " << sizes << "\nTYPE " << types << "\nCOUNT " << counts
        << "\nWIDTH " << w << "\nHEIGHT " << h << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
        << cloud.size() << "\nDATA " << (ascii ? "ascii" : "binary") << "\n";
    const auto xs = cloud.x(), ys = cloud.y(), zs = cloud.z();
    auto packed = [&](std::size_t i) {
        const auto rgb = cloud.rgb();
        return (0xffu << 24) | (std::uint32_t{rgb[3 * i]} << 16) |
               (std::uint32_t{rgb[3 * i + 1]} << 8) | std::uint32_t{rgb[3 * i + 2]};
    };
    if (ascii) {
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            out << fmt::format("{} {} {}", xs[i], ys[i], zs[i]);
            if (kind == PointCloud::ColorKind::kIntensity) out << ' ' << fmt::format("{}", cloud.intensity()[i]);
            if (kind == PointCloud::ColorKind::kRgb) out << ' ' << packed(i);
            out << '\n';
        }
    } else {
        const std::size_t stride = kind == PointCloud::ColorKind::kNone ? 12 : 16;
        std::vector<char> buf(stride * cloud.size());
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            char* p = buf.data() + i * stride;
            std::memcpy(p, &xs[i], 4);
            std::memcpy(p + 4, &ys[i], 4);
            std::memcpy(p + 8, &zs[i], 4);
            if (kind == PointCloud::ColorKind::kIntensity) std::memcpy(p + 12, &cloud.intensity()[i], 4);
            if (kind == PointCloud::ColorKind::kRgb) {
                const std::uint32_t v = packed(i);
                std::memcpy(p + 12, &v, 4);
            }
        }
        out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    }
    if (!out) PERCEPT_THROW("{}: cannot write the cloud", file.string());
}

PointCloud ReadCloud(const fs::path& file) {
    const std::string ext = file.extension().string();
    if (ext == ".pcd") return ReadPcd(file);
    if (ext == ".ply") return ReadPly(file);
    PERCEPT_THROW("{}: unknown cloud format '{}' (use .pcd or .ply)", file.string(), ext);
}

void WriteCloud(const fs::path& file, const PointCloud& cloud, CloudEncoding encoding) {
    const std::string ext = file.extension().string();
    if (ext == ".pcd") return WritePcd(file, cloud, encoding);
    if (ext == ".ply") return WritePly(file, cloud, encoding);
    PERCEPT_THROW("{}: unknown cloud format '{}' (use .pcd or .ply)", file.string(), ext);
}

}  // namespace percept::io
