// Option checks with short, exact messages.
#include "Commands.hpp"

#include <cmath>
#include <cstdlib>

namespace percept::apps {
namespace {

CLI::Validator NumberIn(double lo, bool lo_open, double hi, const std::string& what) {
    return CLI::Validator(
        [=](std::string& s) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            if (end == s.c_str() || *end != '\0')
                return "must be a number, got '" + s.substr(0, 40) + "'";
            if (!std::isfinite(v)) return "must be a finite number, got " + s.substr(0, 40);
            const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
            return ok ? std::string() : "must be " + what + ", got " + s.substr(0, 40);
        },
        what);
}

}  // namespace

CLI::Validator NonNegative() { return NumberIn(0, false, HUGE_VAL, "a number >= 0"); }
CLI::Validator Positive() { return NumberIn(0, true, HUGE_VAL, "a number > 0"); }
CLI::Validator Seconds() { return NumberIn(0, false, 36000, "seconds in [0, 36000]"); }

}  // namespace percept::apps
