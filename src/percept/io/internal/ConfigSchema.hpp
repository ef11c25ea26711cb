#pragma once
// One definition per configuration key (internal to io; includes yaml-cpp through Yaml.hpp).
//
// A configuration struct's keys live in one table: each key's section, name, the member it
// sets, the rule its value must follow and its documentation. From the table come the parser
// (unknown keys, values of the wrong type and values outside their rule are errors naming the
// file, the line and the key), the commented YAML of any configuration (the shipped defaults
// file is the YAML of a default-constructed struct, and a test holds it to that) and the
// reference in Markdown (docs/config.md). The defaults themselves stay where they are, in the
// structs' member initializers.

#include "percept/io/internal/Yaml.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace percept::io::internal {

/// What a number may be: a test and its wording ("a finite number > 0"), used in errors
/// ("must be ...") and in the reference.
struct NumberRule {
    std::function<bool(double)> allows;
    std::string text;
};

NumberRule AnyNumber();         ///< any finite number
NumberRule Positive();          ///< finite, > 0
NumberRule NonNegative();       ///< finite, >= 0
NumberRule Probability();       ///< in [0, 1]
NumberRule AtLeast(double lo);  ///< finite, >= lo
/// In [lo, hi]; an open end excludes its bound ("in (0, 10]").
NumberRule InRange(double lo, double hi, bool lo_open = false, bool hi_open = false);
/// Any other rule, with its own wording.
NumberRule Rule(std::function<bool(double)> allows, std::string text);

/// A number as YAML writes it back: integers plainly, floating point as the shortest text that
/// reads back to the same value, always with a point or an exponent ("2.0", "1e-05", ".inf").
std::string FormatNumber(double v);
std::string FormatNumber(float v);
std::string FormatInteger(long long v);
/// A number in a list, shorter: integral values without the point ("[0, 0.05]").
std::string FormatListNumber(double v);
/// A string as a YAML scalar ("" for empty, quoted where YAML would read it otherwise).
std::string FormatString(const std::string& s);

/// One key: how it is read from its section's map and shown from a configuration.
template <class C>
struct ConfigKey {
    std::string name;
    std::string doc;                               ///< one line per '\n'-separated part
    std::string allowed;                           ///< its rule, for the reference
    std::function<void(const YamlMap&, C&)> read;  ///< called only when the key is present
    std::function<std::string(const C&)> show;     ///< its value, as YAML
};

/// A section: a mapping of keys under one top-level name ("" for top-level keys).
template <class C>
struct ConfigSection {
    std::string name;
    std::string doc;
    std::vector<ConfigKey<C>> keys;
    /// Rules between keys of the section, after its keys are read (optional).
    std::function<void(const YamlMap&, C&)> check;
};

namespace schema_detail {

template <class T>
inline constexpr bool kInteger = std::is_integral_v<T> && !std::is_same_v<T, bool>;

template <class T>
std::string Show(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
        return v ? "true" : "false";
    } else if constexpr (std::is_floating_point_v<T>) {
        return FormatNumber(v);
    } else if constexpr (kInteger<T>) {
        return FormatInteger(static_cast<long long>(v));
    } else {
        return FormatString(v);
    }
}

// Reads a number of type T (present key), checking the rule and T's range.
template <class T>
T ReadNumber(const YamlMap& m, const std::string& key, const NumberRule& rule,
             const std::string& what) {
    if constexpr (kInteger<T>) {
        const long long v = m.GetInt(key);
        const bool fits =
            static_cast<long double>(v) >=
                static_cast<long double>(std::numeric_limits<T>::lowest()) &&
            static_cast<long double>(v) <= static_cast<long double>(std::numeric_limits<T>::max());
        if (!fits || !rule.allows(static_cast<double>(v))) m.Fail(key, what + rule.text);
        return static_cast<T>(v);
    } else {
        const double v = m.GetDouble(key);
        if (!rule.allows(v)) m.Fail(key, what + rule.text);
        return static_cast<T>(v);
    }
}

template <class C, class Get>
using Member = std::remove_reference_t<decltype(std::declval<Get&>()(std::declval<C&>()))>;

}  // namespace schema_detail

/// A number (floating point or integer member), within `rule`. `get` is a generic lambda giving
/// the member: [](auto& c) -> auto& { return c.section.member; }.
template <class C, class Get>
ConfigKey<C> Number(std::string name, Get get, NumberRule rule, std::string doc) {
    using T = schema_detail::Member<C, Get>;
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>,
                  "Number() binds a numeric member");
    ConfigKey<C> k{std::move(name), std::move(doc), rule.text, {}, {}};
    k.read = [key = k.name, get, rule](const YamlMap& m, C& c) {
        get(c) = schema_detail::ReadNumber<T>(m, key, rule, "must be ");
    };
    k.show = [get](const C& c) { return schema_detail::Show<T>(get(c)); };
    return k;
}

/// true or false.
template <class C, class Get>
ConfigKey<C> Flag(std::string name, Get get, std::string doc) {
    ConfigKey<C> k{std::move(name), std::move(doc), "true or false", {}, {}};
    k.read = [key = k.name, get](const YamlMap& m, C& c) { get(c) = m.GetBool(key); };
    k.show = [get](const C& c) { return schema_detail::Show<bool>(get(c)); };
    return k;
}

/// Any string (a file name, a path).
template <class C, class Get>
ConfigKey<C> Text(std::string name, Get get, std::string allowed, std::string doc) {
    ConfigKey<C> k{std::move(name), std::move(doc), std::move(allowed), {}, {}};
    k.read = [key = k.name, get](const YamlMap& m, C& c) { get(c) = m.GetString(key); };
    k.show = [get](const C& c) { return FormatString(get(c)); };
    return k;
}

/// "a, b or c" for a list of names.
std::string ListOfNames(const std::vector<std::string>& names);

/// One of a few names, stored as the value each name maps to (a string member or an enum).
template <class C, class Get, class V>
ConfigKey<C> Choice(std::string name, Get get, std::vector<std::pair<std::string, V>> choices,
                    std::string doc) {
    std::vector<std::string> names;
    for (const auto& [n, v] : choices) names.push_back(n);
    ConfigKey<C> k{std::move(name), std::move(doc), ListOfNames(names), {}, {}};
    k.read = [key = k.name, get, choices, allowed = k.allowed](const YamlMap& m, C& c) {
        const std::string s = m.GetString(key);
        for (const auto& [n, v] : choices)
            if (n == s) {
                get(c) = v;
                return;
            }
        m.Fail(key, "must be " + allowed);
    };
    k.show = [get, choices](const C& c) {
        for (const auto& [n, v] : choices)
            if (v == get(c)) return n;
        return std::string("?");
    };
    return k;
}

/// A string member that must be one of `names`.
template <class C, class Get>
ConfigKey<C> Choice(std::string name, Get get, const std::vector<std::string>& names,
                    std::string doc) {
    std::vector<std::pair<std::string, std::string>> choices;
    for (const auto& n : names) choices.emplace_back(n, n);
    return Choice<C>(std::move(name), get, std::move(choices), std::move(doc));
}

/// A list of numbers in a std::array (exactly its size) or a std::vector (at least one), each
/// within `rule`. `what` names the list's order in errors ("COCO-17 order").
template <class C, class Get>
ConfigKey<C> Numbers(std::string name, Get get, NumberRule rule, std::string what,
                     std::string doc) {
    using L = schema_detail::Member<C, Get>;
    using T = typename L::value_type;
    std::string allowed = "a list of numbers, each " + rule.text;
    ConfigKey<C> k{std::move(name), std::move(doc), std::move(allowed), {}, {}};
    k.read = [key = k.name, get, rule, what](const YamlMap& m, C& c) {
        const std::vector<double> v = m.GetDoubles(key);
        L& list = get(c);
        if constexpr (requires { list.resize(0); }) {
            if (v.empty()) m.Fail(key, "needs at least one value");
            list.resize(v.size());
        } else {
            if (v.size() != list.size())
                m.Fail(key, fmt::format("needs {} values ({})", list.size(), what));
        }
        for (std::size_t i = 0; i < v.size(); ++i) {
            const bool integral_ok = !schema_detail::kInteger<T> || v[i] == std::floor(v[i]);
            if (!std::isfinite(v[i]) || !integral_ok || !rule.allows(v[i]))
                m.Fail(key, fmt::format("values must be {}{}",
                                        schema_detail::kInteger<T> ? "integers, " : "", rule.text));
            list[i] = static_cast<T>(v[i]);
        }
    };
    k.show = [get](const C& c) {
        std::string s = "[";
        for (const auto& x : get(c))
            s += (s.size() > 1 ? ", " : "") +
                 (std::is_floating_point_v<T> ? FormatListNumber(static_cast<double>(x))
                                              : schema_detail::Show<T>(x));
        return s + "]";
    };
    return k;
}

/// A key read and shown by hand (units converted, a file loaded).
template <class C>
ConfigKey<C> Custom(std::string name, std::function<void(const YamlMap&, C&)> read,
                    std::function<std::string(const C&)> show, std::string allowed,
                    std::string doc) {
    return ConfigKey<C>{std::move(name), std::move(doc), std::move(allowed), std::move(read),
                        std::move(show)};
}

/// The table of a configuration struct C.
template <class C>
class ConfigSchema {
public:
    explicit ConfigSchema(std::vector<ConfigSection<C>> sections)
        : sections_(std::move(sections)) {}

    const std::vector<ConfigSection<C>>& sections() const { return sections_; }

    /// Sets in `c` every key `root` holds; rejects any other key.
    void Read(const YamlMap& root, C& c) const {
        std::vector<std::string> top;
        for (const auto& s : sections_) {
            if (s.name.empty()) {
                for (const auto& k : s.keys) top.push_back(k.name);
            } else {
                top.push_back(s.name);
            }
        }
        root.AllowOnly(top);
        for (const auto& s : sections_) {
            if (s.name.empty()) {
                ReadKeys(s, root, c);
            } else if (root.Has(s.name)) {
                ReadKeys(s, root.GetMap(s.name), c);
            }
        }
    }

    /// `c` as commented YAML: `header` (comment lines), then every key with its value and doc.
    std::string Yaml(const C& c, const std::string& header) const;
    /// The reference: a table per section (key, default, allowed values, meaning), for `c`'s
    /// values as the defaults; `title` and `intro` open it.
    std::string Markdown(const C& c, const std::string& title, const std::string& intro) const;

private:
    static void ReadKeys(const ConfigSection<C>& s, const YamlMap& m, C& c) {
        if (!s.name.empty()) {
            std::vector<std::string> names;
            for (const auto& k : s.keys) names.push_back(k.name);
            m.AllowOnly(names);
        }
        for (const auto& k : s.keys)
            if (m.Has(k.name)) k.read(m, c);
        if (s.check) s.check(m, c);
    }

    std::vector<ConfigSection<C>> sections_;
};

/// The layout both writers share: a section's lines, with the docs beside or above.
struct SchemaText {
    struct Line {
        std::string key, value, doc;
    };
    struct Block {
        std::string name, doc;
        std::vector<Line> lines;
        std::vector<std::string> allowed;  ///< per line, for the reference
    };
    static std::string Yaml(const std::vector<Block>& blocks, const std::string& header);
    static std::string Markdown(const std::vector<Block>& blocks, const std::string& title,
                                const std::string& intro);
};

template <class C>
std::vector<SchemaText::Block> SchemaBlocks(const std::vector<ConfigSection<C>>& sections,
                                            const C& c) {
    std::vector<SchemaText::Block> blocks;
    for (const auto& s : sections) {
        SchemaText::Block b{s.name, s.doc, {}, {}};
        for (const auto& k : s.keys) {
            b.lines.push_back({k.name, k.show(c), k.doc});
            b.allowed.push_back(k.allowed);
        }
        blocks.push_back(std::move(b));
    }
    return blocks;
}

template <class C>
std::string ConfigSchema<C>::Yaml(const C& c, const std::string& header) const {
    return SchemaText::Yaml(SchemaBlocks(sections_, c), header);
}

template <class C>
std::string ConfigSchema<C>::Markdown(const C& c, const std::string& title,
                                      const std::string& intro) const {
    return SchemaText::Markdown(SchemaBlocks(sections_, c), title, intro);
}

}  // namespace percept::io::internal
