#include "percept/io/internal/ConfigSchema.hpp"

#include <algorithm>
#include <sstream>

namespace percept::io::internal {

NumberRule Rule(std::function<bool(double)> allows, std::string text) {
    return NumberRule{std::move(allows), std::move(text)};
}

NumberRule AnyNumber() {
    return Rule([](double v) { return std::isfinite(v); }, "a finite number");
}

NumberRule Positive() {
    return Rule([](double v) { return std::isfinite(v) && v > 0; }, "a finite number > 0");
}

NumberRule NonNegative() {
    return Rule([](double v) { return std::isfinite(v) && v >= 0; }, "a finite number >= 0");
}

NumberRule Probability() {
    return Rule([](double v) { return v >= 0 && v <= 1; }, "in [0, 1]");
}

NumberRule AtLeast(double lo) {
    return Rule([lo](double v) { return std::isfinite(v) && v >= lo; }, fmt::format(">= {}", lo));
}

NumberRule InRange(double lo, double hi, bool lo_open, bool hi_open) {
    return Rule(
        [=](double v) {
            return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
        },
        fmt::format("in {}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']'));
}

namespace {

template <class T>
std::string FormatFloating(T v) {
    if (std::isnan(v)) return ".nan";
    if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
    std::string s = fmt::format("{}", v);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

}  // namespace

std::string FormatNumber(double v) { return FormatFloating(v); }
std::string FormatNumber(float v) { return FormatFloating(v); }
std::string FormatInteger(long long v) { return fmt::format("{}", v); }

std::string FormatListNumber(double v) {
    return std::isfinite(v) ? fmt::format("{}", v) : FormatNumber(v);
}

std::string FormatString(const std::string& s) {
    if (s.empty()) return "\"\"";
    // Plain where YAML reads it back as this same string: no indicator first, nothing that
    // starts a comment or a mapping, not a word YAML reads as another type.
    const bool special_start =
        std::string_view("-?:,[]{}#&*!|>'\"%@` ").find(s.front()) != std::string_view::npos;
    const bool special_inside = s.find(": ") != std::string::npos ||
                                s.find(" #") != std::string::npos || s.back() == ' ' ||
                                s.back() == ':';
    static const std::vector<std::string> words = {"true", "false", "yes",  "no",    "on",  "off",
                                                   "null", "~",     "True", "False", "Yes", "No",
                                                   "On",   "Off",   "Null", "NULL"};
    const bool word = std::find(words.begin(), words.end(), s) != words.end();
    bool number = false;
    try {
        std::size_t used = 0;
        (void)std::stod(s, &used);
        number = used == s.size();
    } catch (const std::exception&) {
    }
    if (!special_start && !special_inside && !word && !number) return s;
    std::string q = "\"";
    for (char ch : s) {
        if (ch == '"' || ch == '\\') q += '\\';
        q += ch;
    }
    return q + "\"";
}

std::string ListOfNames(const std::vector<std::string>& names) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
        s += names[i];
    }
    return s;
}

namespace {

std::vector<std::string> SplitLines(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

// "text" padded to the comment column, then "# " and the first doc line; later doc lines on
// their own lines at that column.
constexpr std::size_t kCommentColumn = 35;

constexpr std::size_t kLineWidth = 125;

void AppendWithDoc(std::string& out, const std::string& text, const std::string& doc) {
    const auto lines = SplitLines(doc);
    if (lines.empty()) {
        out += text + '\n';
        return;
    }
    if (std::max(text.size() + 2, kCommentColumn) + 2 + lines[0].size() > kLineWidth) {
        // Too long beside the value: the doc goes above, at the key's indentation.
        const std::string indent(text.find_first_not_of(' '), ' ');
        for (const auto& l : lines) out += indent + "# " + l + '\n';
        out += text + '\n';
        return;
    }
    out += text;
    out += std::string(text.size() + 2 <= kCommentColumn ? kCommentColumn - text.size() : 2, ' ');
    out += "# " + lines[0] + '\n';
    for (std::size_t i = 1; i < lines.size(); ++i)
        out += std::string(kCommentColumn, ' ') + "# " + lines[i] + '\n';
}

std::string Joined(const std::string& doc) {
    std::string s;
    for (const auto& l : SplitLines(doc)) s += (s.empty() ? "" : " ") + l;
    return s;
}

std::string Cell(std::string s) {
    std::string out;
    for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
}

}  // namespace

std::string SchemaText::Yaml(const std::vector<Block>& blocks, const std::string& header) {
    std::string out;
    for (const auto& l : SplitLines(header)) out += l.empty() ? "#\n" : "# " + l + '\n';
    for (const auto& b : blocks) {
        out += '\n';
        if (b.name.empty()) {
            // Top-level keys: the doc above the key.
            for (std::size_t i = 0; i < b.lines.size(); ++i) {
                if (i > 0) out += '\n';
                for (const auto& d : SplitLines(b.lines[i].doc)) out += "# " + d + '\n';
                out += b.lines[i].key + ": " + b.lines[i].value + '\n';
            }
            continue;
        }
        AppendWithDoc(out, b.name + ":", b.doc);
        for (const auto& l : b.lines) AppendWithDoc(out, "  " + l.key + ": " + l.value, l.doc);
    }
    return out;
}

std::string SchemaText::Markdown(const std::vector<Block>& blocks, const std::string& title,
                                 const std::string& intro) {
    std::string out = "# " + title + "\n\n" + intro + "\n";
    for (const auto& b : blocks) {
        out += "\n## " + (b.name.empty() ? std::string("Top level") : "`" + b.name + "`") + "\n\n";
        if (!b.doc.empty()) out += Joined(b.doc) + "\n\n";
        out += "| key | default | allowed | meaning |\n|---|---|---|---|\n";
        for (std::size_t i = 0; i < b.lines.size(); ++i) {
            const auto& l = b.lines[i];
            const std::string key = b.name.empty() ? l.key : b.name + "." + l.key;
            out += "| `" + key + "` | `" + Cell(l.value) + "` | " + Cell(b.allowed[i]) + " | " +
                   Cell(Joined(l.doc)) + " |\n";
        }
    }
    return out;
}

}  // namespace percept::io::internal
