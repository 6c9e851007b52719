#include "core/model/stored_context.h"

#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/json_params.h"

namespace tracer {

std::string ParseStoredContext(const std::string& name, const std::string& spec_json, TerrainContext& ctx) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(spec_json);
  } catch (const nlohmann::json::exception& e) {
    return std::string("context.spec_json is not JSON: ") + e.what();
  }
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&j, "context.spec_json", "", &issues);
  ctx.VisitParams(reader);
  reader.ReportUnknownKeys();
  if (!issues.empty()) return issues.front().ToString();
  if (ctx.name.empty()) ctx.name = name;
  return "";
}

}  // namespace tracer
