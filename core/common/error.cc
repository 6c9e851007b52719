#include "core/common/error.h"

#include <sstream>

namespace tracer {

std::string ValidationIssue::ToString() const {
  std::ostringstream os;
  if (!file.empty()) os << file << ": ";
  os << (pointer.empty() ? "/" : pointer) << ": expected " << expected << ", found " << found;
  if (!hint.empty()) os << " (" << hint << ")";
  return os.str();
}

namespace {
std::string JoinIssues(const std::vector<ValidationIssue>& issues) {
  std::ostringstream os;
  os << issues.size() << (issues.size() == 1 ? " error" : " errors");
  for (const auto& i : issues) os << "\n  " << i.ToString();
  return os.str();
}
}  // namespace

ValidationError::ValidationError(std::vector<ValidationIssue> issues)
    : InputError(JoinIssues(issues)), issues_(std::move(issues)) {}

}  // namespace tracer
