#pragma once
// A context as a result database stores it (context.spec_json: the
// effective JSON it was run with), read back through the same parameter
// visitor that parsed the spec, so analysis and fitting rebuild exactly the
// terrain that was simulated.

#include <string>

#include "core/model/terrain.h"

namespace tracer {

/// Parses `spec_json` into `ctx` with TerrainContext::VisitParams (defaults
/// filled in as when the spec was read). Returns "" on success, else why it
/// could not (not JSON, a parameter out of range, an unknown key).
std::string ParseStoredContext(const std::string& name, const std::string& spec_json, TerrainContext& ctx);

}  // namespace tracer
