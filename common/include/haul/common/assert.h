#pragma once
// The second tier of checks: a broken invariant, something that must never happen whatever the
// input, aborts the process at once with where and why.
//
//   HAUL_ASSERT(index < axes.size(), "the scenario loader checked the ids against the team");
//   HAUL_UNREACHABLE("every RobotMode is handled above");
//
// On failure it prints "<file>:<line>: HAUL_ASSERT(<condition>) failed: <message>" (or
// "<file>:<line>: unreachable code reached: <message>") to stderr and calls std::abort(). Always
// on, in every build type; the message is evaluated only on failure.
//
// It is not for caller errors: bad input from a caller, a file or a flag throws with the names
// and values (std::invalid_argument, ConfigError, UsageError). Nor for the control loop or the
// DDS and CAN callbacks, which reject, count and fail safe instead of stopping the process.
// Header only, so that the fuzzers, compiled on their own, can use it.

#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace haul::internal {

// Prints "<file>:<line>: <what>: <message>" to stderr and aborts. Use the macros below.
[[noreturn]] inline void AssertionFailed(const char* file, int line, std::string_view what,
                                         std::string_view message) {
  std::fprintf(stderr, "%s:%d: %.*s: %.*s\n", file, line, static_cast<int>(what.size()),
               what.data(), static_cast<int>(message.size()), message.data());
  std::fflush(stderr);
  std::abort();
}

}  // namespace haul::internal

#define HAUL_ASSERT(condition, message)                                                           \
  do {                                                                                            \
    if (!(condition)) {                                                                           \
      ::haul::internal::AssertionFailed(__FILE__, __LINE__, "HAUL_ASSERT(" #condition ") failed", \
                                        (message));                                               \
    }                                                                                             \
  } while (false)

#define HAUL_UNREACHABLE(message) \
  ::haul::internal::AssertionFailed(__FILE__, __LINE__, "unreachable code reached", (message))
