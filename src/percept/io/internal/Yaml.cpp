#include "percept/io/internal/Yaml.hpp"

#include "percept/core/Files.hpp"

#include <fstream>
#include <set>
#include <sstream>

namespace percept::io::internal {
namespace {

std::string Describe(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
}

// A key or value quoted in a message, cut to a readable length (a 50 MB key stays out).
std::string Short(const std::string& s) { return s.size() <= 64 ? s : s.substr(0, 61) + "..."; }

// Duplicate keys (the last one would win silently), nesting deeper than any percept file needs,
// and documents that expand (aliases) to more nodes than any percept file has.
void CheckTree(const YAML::Node& n, const std::string& source, int depth, std::size_t& nodes) {
    constexpr int kMaxDepth = 64;
    constexpr std::size_t kMaxNodes = 4'000'000;
    if (depth > kMaxDepth)
        PERCEPT_THROW("{}:{}: nested deeper than {} levels", source, n.Mark().line + 1, kMaxDepth);
    if (++nodes > kMaxNodes)
        PERCEPT_THROW("{}: more than {} YAML nodes (aliases expanding?): not a percept file", source, kMaxNodes);
    if (n.IsMap()) {
        std::set<std::string> seen;
        for (const auto& kv : n) {
            if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second)
                PERCEPT_THROW("{}:{}: duplicate key '{}'", source, kv.first.Mark().line + 1, Short(kv.first.Scalar()));
            CheckTree(kv.second, source, depth + 1, nodes);
        }
    } else if (n.IsSequence()) {
        for (const auto& e : n) CheckTree(e, source, depth + 1, nodes);
    }
}

}  // namespace

YAML::Node LoadYamlString(const std::string& text, const std::string& source) {
    try {
        YAML::Node root = YAML::Load(text);
        if (!root || root.IsNull()) PERCEPT_THROW("{}: the file is empty", source);
        std::size_t nodes = 0;
        CheckTree(root, source, 0, nodes);
        return root;
    } catch (const YAML::Exception& e) {
        PERCEPT_THROW("{}:{}:{}: malformed YAML: {}", source, e.mark.line + 1, e.mark.column + 1,
                      e.msg);
    }
}

YAML::Node LoadYamlFile(const std::filesystem::path& file) {
    RequireRegularFile(file, "YAML file");
    std::ifstream in(file, std::ios::binary);
    if (!in) PERCEPT_THROW("{}: cannot open the file", file.string());
    std::ostringstream text;
    text << in.rdbuf();
    return LoadYamlString(text.str(), file.string());
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
    if (!node_.IsMap()) {
        PERCEPT_THROW("{}:{}: {} must be a mapping of keys to values, got {}", file_,
                      node_.Mark().line + 1, path_.empty() ? "the document" : path_,
                      Describe(node_));
    }
}

std::string YamlMap::FieldPath(const std::string& key) const {
    if (key.empty()) return path_;
    return path_.empty() ? key : path_ + "." + key;
}

int YamlMap::LineOf(const std::string& key) const {
    if (!key.empty()) {
        for (const auto& kv : node_) {
            if (kv.first.Scalar() == key) return kv.second.Mark().line + 1;
        }
    }
    return node_.Mark().line + 1;
}

std::string YamlMap::Where(const std::string& key) const {
    return fmt::format("{}:{}: {}", file_, LineOf(key), FieldPath(key));
}

void YamlMap::Fail(const std::string& key, const std::string& message) const {
    PERCEPT_THROW("{}: {}", Where(key), message);
}

void YamlMap::AllowOnly(std::initializer_list<std::string_view> allowed) const {
    AllowOnly(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlMap::AllowOnly(const std::vector<std::string>& allowed) const {
    for (const auto& kv : node_) {
        const std::string key = kv.first.Scalar();
        bool ok = false;
        for (const std::string& a : allowed) ok = ok || a == key;
        if (!ok) {
            std::string list;
            for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
            PERCEPT_THROW("{}:{}: unknown key '{}' in {} (allowed: {})", file_,
                          kv.first.Mark().line + 1, key, path_.empty() ? "the document" : path_,
                          list);
        }
    }
}

bool YamlMap::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

YAML::Node YamlMap::Required(const std::string& key) const {
    YAML::Node n = node_[key];
    if (!n) PERCEPT_THROW("{}:{}: missing required key '{}'", file_, LineOf({}), FieldPath(key));
    return n;
}

std::string YamlMap::GetString(const std::string& key) const {
    const YAML::Node n = Required(key);
    if (!n.IsScalar()) Fail(key, "expected text, got " + Describe(n));
    return n.Scalar();
}
std::string YamlMap::GetString(const std::string& key, const std::string& fallback) const {
    return Has(key) ? GetString(key) : fallback;
}

double YamlMap::GetDouble(const std::string& key) const {
    const YAML::Node n = Required(key);
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
        Fail(key, "expected a number, got " + Describe(n));
    }
    return v;
}
double YamlMap::GetDouble(const std::string& key, double fallback) const {
    return Has(key) ? GetDouble(key) : fallback;
}

long long YamlMap::GetInt(const std::string& key) const {
    const YAML::Node n = Required(key);
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
        Fail(key, "expected an integer, got " + Describe(n));
    }
    return v;
}
long long YamlMap::GetInt(const std::string& key, long long fallback) const {
    return Has(key) ? GetInt(key) : fallback;
}

bool YamlMap::GetBool(const std::string& key) const {
    const YAML::Node n = Required(key);
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
        Fail(key, "expected true or false, got " + Describe(n));
    }
    return v;
}
bool YamlMap::GetBool(const std::string& key, bool fallback) const {
    return Has(key) ? GetBool(key) : fallback;
}

std::vector<double> YamlMap::GetDoubles(const std::string& key, int expected_size) const {
    const YAML::Node n = Required(key);
    if (!n.IsSequence()) Fail(key, "expected a list of numbers, got " + Describe(n));
    std::vector<double> out;
    for (const auto& item : n) {
        double v = 0;
        if (!item.IsScalar() || !YAML::convert<double>::decode(item, v)) {
            Fail(key, "expected a list of numbers, found " + Describe(item));
        }
        out.push_back(v);
    }
    if (expected_size >= 0 && static_cast<int>(out.size()) != expected_size) {
        Fail(key, fmt::format("expected {} numbers, got {}", expected_size, out.size()));
    }
    return out;
}

std::vector<std::string> YamlMap::GetStrings(const std::string& key) const {
    const YAML::Node n = Required(key);
    if (!n.IsSequence()) Fail(key, "expected a list of names, got " + Describe(n));
    std::vector<std::string> out;
    for (const auto& item : n) {
        if (!item.IsScalar()) Fail(key, "expected a list of names, found " + Describe(item));
        out.push_back(item.Scalar());
    }
    return out;
}

YamlMap YamlMap::GetMap(const std::string& key) const {
    return YamlMap(Required(key), file_, FieldPath(key));
}

std::vector<YamlMap> YamlMap::GetMaps(const std::string& key) const {
    const YAML::Node n = Required(key);
    if (!n.IsSequence()) Fail(key, "expected a list, got " + Describe(n));
    std::vector<YamlMap> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
        out.emplace_back(n[i], file_, fmt::format("{}[{}]", FieldPath(key), i));
    }
    return out;
}

}  // namespace percept::io::internal
