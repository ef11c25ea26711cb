#pragma once
/// Time: stamps are int64 nanoseconds since an arbitrary epoch (the recording's or the clock's).

#include <cmath>
#include <cstdint>

namespace percept {

/// A point in time in nanoseconds.
using Stamp = std::int64_t;

constexpr Stamp kNanosPerSecond = 1'000'000'000;

/// Seconds as a double from a stamp or a stamp difference.
constexpr double ToSeconds(Stamp ns) { return static_cast<double>(ns) * 1e-9; }

/// Nanoseconds from seconds, rounded to the nearest nanosecond.
inline Stamp FromSeconds(double s) { return static_cast<Stamp>(std::llround(s * 1e9)); }

}  // namespace percept
