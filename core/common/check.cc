#include "core/common/check.h"

namespace tracer::detail {

void ThrowInvariant(const char* condition, const char* file, int line,
                    const std::string& message) {
  std::ostringstream os;
  os << "invariant violated: " << condition << " at " << file << ":" << line;
  if (!message.empty()) os << ": " << message;
  throw InvariantError(os.str());
}

}  // namespace tracer::detail
