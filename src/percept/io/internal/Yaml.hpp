#pragma once
// Strict YAML reading for percept's files (internal to io; includes yaml-cpp).
//
// Every error names the file, the line and the dotted path of the field, and unknown keys are
// rejected so that a typo never silently falls back to a default.

#include "percept/core/Error.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace percept::io::internal {

/// Parses a YAML file; throws percept::Error naming the file and the line on any problem.
YAML::Node LoadYamlFile(const std::filesystem::path& file);
/// Parses YAML text; `source` names it in errors.
YAML::Node LoadYamlString(const std::string& text, const std::string& source);

/// A YAML mapping being read, with where it came from for error messages.
class YamlMap {
public:
    /// Throws unless `node` is a mapping.
    YamlMap(YAML::Node node, std::string file, std::string path);

    /// Rejects keys not in `allowed` with an error listing the allowed ones.
    void AllowOnly(std::initializer_list<std::string_view> allowed) const;
    void AllowOnly(const std::vector<std::string>& allowed) const;
    bool Has(const std::string& key) const;

    std::string GetString(const std::string& key) const;
    std::string GetString(const std::string& key, const std::string& fallback) const;
    double GetDouble(const std::string& key) const;
    double GetDouble(const std::string& key, double fallback) const;
    long long GetInt(const std::string& key) const;
    long long GetInt(const std::string& key, long long fallback) const;
    bool GetBool(const std::string& key) const;
    bool GetBool(const std::string& key, bool fallback) const;
    /// A sequence of numbers; `expected_size` < 0 accepts any length.
    std::vector<double> GetDoubles(const std::string& key, int expected_size = -1) const;
    std::vector<std::string> GetStrings(const std::string& key) const;

    YamlMap GetMap(const std::string& key) const;
    /// The elements of a sequence of mappings.
    std::vector<YamlMap> GetMaps(const std::string& key) const;

    /// "file:line: path.key" for messages.
    std::string Where(const std::string& key = {}) const;
    [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }
    const YAML::Node& node() const { return node_; }

private:
    YAML::Node Required(const std::string& key) const;
    std::string FieldPath(const std::string& key) const;
    int LineOf(const std::string& key) const;

    YAML::Node node_;
    std::string file_;
    std::string path_;
};

}  // namespace percept::io::internal
