#pragma once
// Always-on invariant checks. Unlike assert(), these hold in Release builds:
// an invariant that can fail in production must fail loudly there too.

#include <sstream>
#include <stdexcept>
#include <string>

namespace tracer {

/// Thrown when an internal invariant is violated (a bug, not bad input).
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] void ThrowInvariant(const char* condition, const char* file, int line,
                                 const std::string& message);
}  // namespace detail

}  // namespace tracer

/// TRACER_CHECK(cond) << nothing; use TRACER_CHECK_MSG for a message.
#define TRACER_CHECK(cond)                                                   \
  do {                                                                       \
    if (!(cond)) ::tracer::detail::ThrowInvariant(#cond, __FILE__, __LINE__, \
                                                  std::string());            \
  } while (0)

#define TRACER_CHECK_MSG(cond, msg)                                          \
  do {                                                                       \
    if (!(cond)) {                                                           \
      std::ostringstream tracer_check_os_;                                   \
      tracer_check_os_ << msg;                                               \
      ::tracer::detail::ThrowInvariant(#cond, __FILE__, __LINE__,            \
                                       tracer_check_os_.str());              \
    }                                                                        \
  } while (0)
