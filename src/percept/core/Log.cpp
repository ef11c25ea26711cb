#include "percept/core/Log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <mutex>
#include <unordered_map>

namespace percept::log {
namespace {

std::atomic<Level> g_level{Level::kInfo};

spdlog::logger& Logger() {
    static std::shared_ptr<spdlog::logger> logger = [] {
        auto l = spdlog::stderr_color_mt("percept");
        l->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
        l->set_level(spdlog::level::trace);  // filtering happens in Enabled()
        return l;
    }();
    return *logger;
}

spdlog::level::level_enum ToSpd(Level level) {
    switch (level) {
        case Level::kTrace: return spdlog::level::trace;
        case Level::kDebug: return spdlog::level::debug;
        case Level::kInfo: return spdlog::level::info;
        case Level::kWarn: return spdlog::level::warn;
        case Level::kError: return spdlog::level::err;
        case Level::kOff: return spdlog::level::off;
    }
    return spdlog::level::info;
}

struct LimitState {
    std::chrono::steady_clock::time_point last;
    long suppressed = 0;
};

}  // namespace

void SetLevel(Level level) { g_level.store(level); }
Level GetLevel() { return g_level.load(); }

std::optional<Level> ParseLevel(std::string_view text) {
    std::string lower(text);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (Level l : {Level::kTrace, Level::kDebug, Level::kInfo, Level::kWarn, Level::kError,
                    Level::kOff}) {
        if (lower == LevelName(l)) return l;
    }
    if (lower == "warning") return Level::kWarn;
    return std::nullopt;
}

std::string_view LevelName(Level level) {
    switch (level) {
        case Level::kTrace: return "trace";
        case Level::kDebug: return "debug";
        case Level::kInfo: return "info";
        case Level::kWarn: return "warn";
        case Level::kError: return "error";
        case Level::kOff: return "off";
    }
    return "info";
}

void Write(Level level, std::string_view message) {
    if (!Enabled(level)) return;
    Logger().log(ToSpd(level), "{}", message);
}

long AllowLimited(std::string_view cause, double period_s) {
    static std::mutex mutex;
    static std::unordered_map<std::string, LimitState> states;
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex);
    auto [it, inserted] = states.try_emplace(std::string(cause));
    LimitState& s = it->second;
    const auto period = std::chrono::duration<double>(period_s);
    if (inserted || now - s.last >= period) {
        const long suppressed = s.suppressed;
        s.last = now;
        s.suppressed = 0;
        return suppressed;
    }
    ++s.suppressed;
    return -1;
}

}  // namespace percept::log
