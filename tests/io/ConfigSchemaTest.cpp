// The configuration key table (io/internal/ConfigSchema.hpp): one definition per key gives the
// parser, the written YAML and the reference; what it writes reads back to the same values.
#include "percept/core/Error.hpp"
#include "percept/io/internal/ConfigSchema.hpp"

#include <gtest/gtest.h>

#include <array>

namespace percept::io::internal {
namespace {

enum class Mode { kFast, kSlow };

struct Toy {
    double rate = 2.0;
    int count = 3;
    std::uint8_t small = 1;
    float gain = 0.3f;
    bool on = true;
    std::string name = "plain";
    std::string kind = "a";
    Mode mode = Mode::kFast;
    std::array<double, 3> weights = {0, 0.5, 1};
    std::vector<int> sizes = {1, 2};
};

#define PERCEPT_AT(path) \
    [](auto& c) -> auto& { return c.path; }

const ConfigSchema<Toy>& Schema() {
    static const ConfigSchema<Toy> s({
        ConfigSection<Toy>{
            "", "", {Number<Toy>("rate", PERCEPT_AT(rate), Positive(), "per second")}, {}},
        ConfigSection<Toy>{
            "part",
            "a section",
            {
                Number<Toy>("count", PERCEPT_AT(count), InRange(1, 10), "how many"),
                Number<Toy>("small", PERCEPT_AT(small), AtLeast(0), "a byte"),
                Number<Toy>("gain", PERCEPT_AT(gain), Probability(), "a float"),
                Flag<Toy>("on", PERCEPT_AT(on), "a flag"),
                Text<Toy>("name", PERCEPT_AT(name), "any text", "a name"),
                Choice<Toy>("kind", PERCEPT_AT(kind), std::vector<std::string>{"a", "b", "c"},
                            "a choice"),
                Choice<Toy>("mode", PERCEPT_AT(mode),
                            std::vector<std::pair<std::string, Mode>>{
                                {"fast", Mode::kFast}, {"slow", Mode::kSlow}},
                            "an enum"),
                Numbers<Toy>("weights", PERCEPT_AT(weights), Probability(), "x, y, z",
                             "three weights"),
                Numbers<Toy>("sizes", PERCEPT_AT(sizes), AtLeast(1), "", "some sizes"),
            },
            [](const YamlMap& m, Toy& t) {
                if (t.count > 5 && !t.on) m.Fail("count", "above 5 needs on");
            }},
    });
    return s;
}

#undef PERCEPT_AT

Toy Parse(const std::string& text) {
    Toy t;
    Schema().Read(YamlMap(LoadYamlString(text, "toy.yaml"), "toy.yaml", ""), t);
    return t;
}

std::string ErrorOf(const std::string& text) {
    try {
        Parse(text);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(ConfigSchema, ReadsEveryKindOfKey) {
    const Toy t = Parse(
        "rate: 4\npart: {count: 7, small: 200, gain: 0.25, on: true, name: x, kind: c, mode: "
        "slow,\n"
        "       weights: [0.1, 0.2, 0.3], sizes: [5]}\n");
    EXPECT_EQ(t.rate, 4.0);
    EXPECT_EQ(t.count, 7);
    EXPECT_EQ(t.small, 200);
    EXPECT_EQ(t.gain, 0.25f);
    EXPECT_EQ(t.name, "x");
    EXPECT_EQ(t.kind, "c");
    EXPECT_EQ(t.mode, Mode::kSlow);
    EXPECT_EQ(t.weights[2], 0.3);
    EXPECT_EQ(t.sizes, std::vector<int>{5});
    const Toy d = Parse("rate: 1\n");
    EXPECT_EQ(d.count, 3);  // absent keys keep the member's default
}

TEST(ConfigSchema, MistakesNameTheLineTheKeyAndTheRule) {
    EXPECT_NE(ErrorOf("part:\n  cont: 1\n").find("toy.yaml:2: unknown key 'cont'"),
              std::string::npos);
    EXPECT_NE(ErrorOf("parts: {}\n").find("unknown key 'parts'"), std::string::npos);
    EXPECT_NE(ErrorOf("rate: 0\n").find("rate: must be a finite number > 0"), std::string::npos)
        << ErrorOf("rate: 0\n");
    EXPECT_NE(ErrorOf("rate: .inf\n").find("rate"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {count: 11}\n").find("must be in [1, 10]"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {count: 2.5}\n").find("count"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {small: 256}\n").find("small"),
              std::string::npos);  // beyond the member's type
    EXPECT_NE(ErrorOf("part: {count: 99999999999}\n").find("count"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {kind: d}\n").find("must be a, b or c"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {mode: medium}\n").find("must be fast or slow"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {weights: [0, 1]}\n").find("needs 3 values (x, y, z)"),
              std::string::npos);
    EXPECT_NE(ErrorOf("part: {weights: [0, 1, 2]}\n").find("values must be in [0, 1]"),
              std::string::npos);
    EXPECT_NE(ErrorOf("part: {sizes: [1.5]}\n").find("integers"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {sizes: []}\n").find("at least one"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {on: maybe}\n").find("on"), std::string::npos);
    EXPECT_NE(ErrorOf("part: {count: 6, on: false}\n").find("above 5 needs on"), std::string::npos);
}

TEST(ConfigSchema, WhatItWritesReadsBackTheSame) {
    for (const std::string& name :
         {std::string("yes"), std::string(""), std::string("1.5"), std::string("a: b"),
          std::string("#x"), std::string("say \"hi\""), std::string("- item"),
          std::string("path/to file.yaml"), std::string("null")}) {
        Toy t;
        t.name = name;
        t.gain = 0.1f;
        t.rate = 1e-7;
        t.small = 255;
        const std::string yaml = Schema().Yaml(t, "a toy");
        const Toy back = Parse(yaml);
        EXPECT_EQ(back.name, name) << yaml;
        EXPECT_EQ(back.gain, 0.1f);
        EXPECT_EQ(back.rate, 1e-7);
        EXPECT_EQ(back.small, 255);
        EXPECT_EQ(Schema().Yaml(back, "a toy"), yaml);
    }
    const std::string yaml = Schema().Yaml(Toy{}, "a toy");
    EXPECT_EQ(yaml.rfind("# a toy\n", 0), 0u) << yaml;
    EXPECT_NE(yaml.find("# per second\nrate: 2.0\n"), std::string::npos)
        << yaml;                                                      // top-level docs above
    EXPECT_NE(yaml.find("  gain: 0.3 "), std::string::npos) << yaml;  // a float's shortest text
    EXPECT_NE(yaml.find("  weights: [0, 0.5, 1] "), std::string::npos) << yaml;
    EXPECT_NE(yaml.find("  mode: fast "), std::string::npos) << yaml;
    const std::string md = Schema().Markdown(Toy{}, "Toy", "All keys.");
    EXPECT_NE(md.find("| `part.count` | `3` | in [1, 10] | how many |"), std::string::npos) << md;
}

TEST(ConfigSchema, NumbersAreWrittenToReadBack) {
    EXPECT_EQ(FormatNumber(2.0), "2.0");
    EXPECT_EQ(FormatNumber(0.1), "0.1");
    EXPECT_EQ(FormatNumber(1.0 / 6), "0.16666666666666666");
    EXPECT_EQ(FormatNumber(1e300), "1e+300");
    EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), ".inf");
    EXPECT_EQ(FormatNumber(0.3f), "0.3");
    EXPECT_EQ(FormatListNumber(0.0), "0");
    EXPECT_EQ(FormatString("1"), "\"1\"");
    EXPECT_EQ(FormatString("true"), "\"true\"");
    EXPECT_EQ(FormatString("models/a.json"), "models/a.json");
}

}  // namespace
}  // namespace percept::io::internal
