#include "percept/io/internal/Csv.hpp"

#include <charconv>
#include <cmath>

namespace percept::io::internal {

std::vector<std::string> SplitCsv(const std::string& line) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos
                                                                    : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    for (std::string& s : out) {
        while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
        while (!s.empty() && s.front() == ' ') s.erase(s.begin());
    }
    return out;
}

CsvReader::CsvReader(const std::filesystem::path& file,
                     const std::vector<std::string>& expected_header)
    : file_(file), in_(file), columns_(expected_header.size()) {
    if (!in_) PERCEPT_THROW("{}: cannot open the file", file.string());
    std::string line;
    while (std::getline(in_, line)) {
        ++line_;
        if (line.empty() || line[0] == '#') continue;
        const auto header = SplitCsv(line);
        if (header != expected_header) {
            std::string want;
            for (const auto& h : expected_header) want += (want.empty() ? "" : ",") + h;
            Fail(fmt::format("header is '{}', expected '{}'", line, want));
        }
        return;
    }
    Fail("the file has no header line");
}

bool CsvReader::Next(std::vector<std::string>& fields) {
    std::string line;
    while (std::getline(in_, line)) {
        ++line_;
        if (line.empty() || line == "\r" || line[0] == '#') continue;
        fields = SplitCsv(line);
        if (fields.size() != columns_) {
            Fail(fmt::format("expected {} fields, got {}", columns_, fields.size()));
        }
        return true;
    }
    return false;
}

std::int64_t CsvReader::ParseInt(const std::string& field, const char* column) const {
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (ec != std::errc() || ptr != field.data() + field.size() || field.empty()) {
        Fail(fmt::format("column {}: '{}' is not an integer", column, field));
    }
    return v;
}

double CsvReader::ParseDouble(const std::string& field, const char* column) const {
    double v = 0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (ec != std::errc() || ptr != field.data() + field.size() || field.empty() ||
        !std::isfinite(v)) {
        Fail(fmt::format("column {}: '{}' is not a finite number", column, field));
    }
    return v;
}

void CsvReader::Fail(const std::string& message) const {
    PERCEPT_THROW("{}:{}: {}", file_.string(), line_, message);
}

}  // namespace percept::io::internal
