#pragma once
/// Errors and preconditions.
///
/// Setup, configuration and I/O throw percept::Error with a message that says what was wrong
/// and what to do about it. The per-frame hot path does not throw; it returns std::optional or
/// a small result type and counts what it dropped.

#include <fmt/format.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace percept {

/// The one exception type percept throws. what() is a single line meant for the user.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A message as a terminal should show it: one line of at most `max_bytes` (the rest replaced by
/// "... (N more bytes)"), valid UTF-8 kept, every other byte and every control character written
/// as \xHH. Messages quote what they found in a file, and a binary file or a huge line would
/// otherwise go to the terminal as it is.
std::string PrintableMessage(std::string_view text, std::size_t max_bytes = 2000);

namespace detail {
[[noreturn]] void ThrowEnsureFailure(const char* condition, const char* file, int line,
                                     const std::string& message);
}  // namespace detail

}  // namespace percept

/// Throws percept::Error("<message> [<condition> failed at file:line]") when cond is false.
/// The message is an fmt format string followed by its arguments.
#define PERCEPT_ENSURE(cond, ...)                                                        \
    do {                                                                                 \
        if (!(cond)) {                                                                   \
            ::percept::detail::ThrowEnsureFailure(#cond, __FILE__, __LINE__,             \
                                                  ::fmt::format(__VA_ARGS__));           \
        }                                                                                \
    } while (false)

/// Throws percept::Error with an fmt-formatted message.
#define PERCEPT_THROW(...) throw ::percept::Error(::fmt::format(__VA_ARGS__))
