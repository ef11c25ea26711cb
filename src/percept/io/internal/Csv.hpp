#pragma once
// Minimal strict CSV reading for percept's index files (internal to io): comma-separated,
// no quoting, a header line, '#' comments. Errors name the file and the line.

#include "percept/core/Error.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace percept::io::internal {

class CsvReader {
public:
    /// Opens `file` and checks that its header equals `expected_header`.
    CsvReader(const std::filesystem::path& file, const std::vector<std::string>& expected_header);
    /// Reads the next data row into `fields`; false at the end of the file. Throws when the row
    /// does not have as many fields as the header.
    bool Next(std::vector<std::string>& fields);

    std::int64_t ParseInt(const std::string& field, const char* column) const;
    double ParseDouble(const std::string& field, const char* column) const;
    [[noreturn]] void Fail(const std::string& message) const;
    int line() const { return line_; }

private:
    std::filesystem::path file_;
    std::ifstream in_;
    std::size_t columns_ = 0;
    int line_ = 0;
};

/// Splits a line at commas (no quoting).
std::vector<std::string> SplitCsv(const std::string& line);

}  // namespace percept::io::internal
