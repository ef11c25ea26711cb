#include "percept/core/Error.hpp"

#include <cstdint>
#include <filesystem>

namespace percept {
namespace {

// The length of the valid UTF-8 sequence at s[i] (1 to 4), or 0 if it is not one (overlong
// forms, surrogates and code points beyond U+10FFFF included).
std::size_t Utf8Length(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = b(i);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1F;
    else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0F;
    else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07;
    else return 0;
    if (i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k) {
        if ((b(i + k) & 0xC0) != 0x80) return 0;
        cp = (cp << 6) | (b(i + k) & 0x3F);
    }
    if ((n == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return 0;
    return n;
}

}  // namespace

std::string PrintableMessage(std::string_view text, std::size_t max_bytes) {
    std::string out;
    std::size_t i = 0;
    while (i < text.size() && out.size() < max_bytes) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7F) {
            out += static_cast<char>(c);
            ++i;
        } else if (const std::size_t n = c >= 0x80 ? Utf8Length(text, i) : 0; n > 0) {
            out.append(text.substr(i, n));
            i += n;
        } else {
            out += fmt::format("\\x{:02x}", c);
            ++i;
        }
    }
    if (i < text.size()) out += fmt::format("... ({} more bytes)", text.size() - i);
    return out;
}

namespace detail {

void ThrowEnsureFailure(const char* condition, const char* file, int line,
                        const std::string& message) {
    const std::string where = std::filesystem::path(file).filename().string();
    throw Error(fmt::format("{} [{} failed at {}:{}]", message, condition, where, line));
}

}  // namespace detail
}  // namespace percept
