#include "analysis/common/context_spec.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/json_params.h"

namespace tracer::analysis {

namespace {

ContextDifficulty Family(std::string family, std::string parameter, std::string unit, double difficulty) {
  return {std::move(family), std::move(parameter), std::move(unit), difficulty, ""};
}

// The lowest value a patch gives for `member` (NaN: no patch gives one).
double LowestPatch(const std::vector<GroundPatch>& patches, double GroundPatch::*member) {
  double lo = std::numeric_limits<double>::quiet_NaN();
  for (const GroundPatch& p : patches)
    if (!std::isnan(p.*member) && !(p.*member >= lo)) lo = p.*member;
  return lo;
}

ContextDifficulty PatchFamily(const TerrainContext& c) {
  const double mu = LowestPatch(c.patches, &GroundPatch::friction);
  if (!std::isnan(mu)) return Family("patches", "patches[].friction", "1", mu);
  return Family("patches", "patches[].contact_stiffness_Npm", "N/m",
                LowestPatch(c.patches, &GroundPatch::contact_stiffness_Npm));
}

// Every ground property of `c` that differs from plain rigid ground of
// friction 1 without payload, as a family.
std::vector<ContextDifficulty> GroundFamilies(const TerrainContext& c) {
  std::vector<ContextDifficulty> out;
  if (c.friction != 1.0) out.push_back(Family("friction", "friction", "1", c.friction));
  if (c.contact_stiffness_Npm > 0)
    out.push_back(Family("compliance", "contact_stiffness_Npm", "N/m", c.contact_stiffness_Npm));
  if (c.payload_kg > 0) out.push_back(Family("payload", "payload_kg", "kg", c.payload_kg));
  if (!c.patches.empty()) out.push_back(PatchFamily(c));
  if (c.terrain.type != "perlin" && c.terrain.roughness_m > 0)
    out.push_back(Family("roughness", "terrain.roughness_m", "m", c.terrain.roughness_m));
  return out;
}

}  // namespace

ContextDifficulty DeriveDifficulty(const TerrainContext& c) {
  const TerrainParams& t = c.terrain;
  std::vector<ContextDifficulty> set = GroundFamilies(c);
  if (t.type == "perlin") set.insert(set.begin(), Family("perlin", "terrain.amplitude_m", "m", t.amplitude_m));
  if (t.type == "slope") set.insert(set.begin(), Family("slope", "terrain.slope_rad", "rad", t.slope_rad));
  if (t.type == "stairs") set.insert(set.begin(), Family("stairs", "terrain.step_height_m", "m", t.step_height_m));
  if (t.type == "blocks") set.insert(set.begin(), Family("blocks", "terrain.block_height_m", "m", t.block_height_m));
  if (set.empty()) return Family("flat", "", "", 0.0);
  if (set.size() == 1) return set.front();
  ContextDifficulty mixed = Family("mixed", "", "", std::numeric_limits<double>::quiet_NaN());
  for (const ContextDifficulty& f : set)
    mixed.note += fmt::format("{}{} = {}", mixed.note.empty() ? "sets " : ", ", f.parameter, f.difficulty);
  return mixed;
}

ContextDifficulty DeriveDifficultyFromJson(const std::string& name, const std::string& spec_json) {
  TerrainContext ctx;
  const std::string note = ParseStoredContext(name, spec_json, ctx);
  if (note.empty()) return DeriveDifficulty(ctx);
  ContextDifficulty d = Family("unknown", "", "", std::numeric_limits<double>::quiet_NaN());
  d.note = note;
  return d;
}

}  // namespace tracer::analysis
