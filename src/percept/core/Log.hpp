#pragma once
/// Logging. The level policy (docs/logging.md):
///  - error: the job cannot go on as asked, or data was lost (a file could not be written).
///  - warn:  something degraded but the job goes on (a frame dropped, a message rejected, a
///           camera silent). Per-frame causes are rate-limited with WarnLimited().
///  - info:  lifecycle and summaries: start, configuration loaded, outputs written, totals.
///           Never once per frame.
///  - debug: per-frame facts useful when diagnosing (counts, timings).
///  - trace: inner-loop detail; compiled in, off unless asked for.
/// Algorithm code logs nothing; io, net, pipeline and apps do. Messages go to stderr.

#include <fmt/format.h>

#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace percept::log {

enum class Level { kTrace = 0, kDebug, kInfo, kWarn, kError, kOff };

/// Sets the global threshold; messages below it are discarded. Default: kInfo.
void SetLevel(Level level);
Level GetLevel();
/// Parses "trace", "debug", "info", "warn", "error" or "off" (case-insensitive).
std::optional<Level> ParseLevel(std::string_view text);
std::string_view LevelName(Level level);
inline bool Enabled(Level level) { return level >= GetLevel() && level != Level::kOff; }

/// Writes one message at the given level (no formatting).
void Write(Level level, std::string_view message);

template <typename... Args>
void Trace(fmt::format_string<Args...> f, Args&&... args) {
    if (Enabled(Level::kTrace)) Write(Level::kTrace, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void Debug(fmt::format_string<Args...> f, Args&&... args) {
    if (Enabled(Level::kDebug)) Write(Level::kDebug, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void Info(fmt::format_string<Args...> f, Args&&... args) {
    if (Enabled(Level::kInfo)) Write(Level::kInfo, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void Warn(fmt::format_string<Args...> f, Args&&... args) {
    if (Enabled(Level::kWarn)) Write(Level::kWarn, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void Error(fmt::format_string<Args...> f, Args&&... args) {
    if (Enabled(Level::kError)) Write(Level::kError, fmt::format(f, std::forward<Args>(args)...));
}

/// Decides whether a message about `cause` may be written now: the first one of each cause is,
/// then at most one per `period_s` seconds (wall clock). Returns the number of messages of this
/// cause suppressed since the last one written (>= 0), or -1 when this one must be suppressed.
long AllowLimited(std::string_view cause, double period_s);

/// A warning rate-limited per cause: at most one per `period_s`; the suppressed count is added.
template <typename... Args>
void WarnLimited(std::string_view cause, double period_s, fmt::format_string<Args...> f,
                 Args&&... args) {
    if (!Enabled(Level::kWarn)) return;
    const long suppressed = AllowLimited(cause, period_s);
    if (suppressed < 0) return;
    std::string message = fmt::format(f, std::forward<Args>(args)...);
    if (suppressed > 0) message += fmt::format(" ({} similar suppressed)", suppressed);
    Write(Level::kWarn, message);
}

}  // namespace percept::log
