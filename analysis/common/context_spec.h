#pragma once
// The terrain family and difficulty a capability sweep varies, of a context
// as stored (ParseStoredContext, core/model/stored_context.h).

#include <limits>
#include <string>

#include "core/model/stored_context.h"  // ParseStoredContext
#include "core/model/terrain.h"

namespace tracer::analysis {

/// Which difficulty a context sets, for sweeps that vary one difficulty per
/// family. The rule (docs/analysis.md):
///
///   terrain.type perlin → "perlin", difficulty terrain.amplitude_m
///                slope  → "slope",  terrain.slope_rad
///                stairs → "stairs", terrain.step_height_m
///                blocks → "blocks", terrain.block_height_m
///   flat terrain, by the one ground property that differs from plain rigid
///   ground of friction 1 without payload:
///     friction ≠ 1              → "friction",   difficulty friction
///     contact_stiffness_Npm > 0 → "compliance", difficulty the stiffness
///     payload_kg > 0            → "payload",    difficulty payload_kg
///     patches non-empty         → "patches",    difficulty the lowest patch
///         friction (parameter "patches[].friction"); when no patch sets a
///         friction, the lowest patch stiffness ("patches[].
///         contact_stiffness_Npm")
///     terrain.roughness_m > 0   → "roughness",  difficulty roughness_m
///     none of these             → "flat", difficulty 0
///
/// A context that sets more than one of them (a perlin context with
/// friction 0.6, flat ground with both a payload and patches, an overlay on
/// slope, stairs or blocks) is "mixed": it varies two things at once, its
/// difficulty is NaN and the note says what it sets. Lower friction and
/// lower stiffness are the harder ends of their families.
struct ContextDifficulty {
  std::string family;     ///< see above; "unknown" when the spec could not be read
  std::string parameter;  ///< the spec key, e.g. "terrain.amplitude_m", "patches[].friction"
  std::string unit;       ///< "m", "rad", "1", "N/m", "kg"
  double difficulty = std::numeric_limits<double>::quiet_NaN();
  std::string note;       ///< for mixed and unknown contexts
};
ContextDifficulty DeriveDifficulty(const TerrainContext& ctx);

/// DeriveDifficulty of the stored JSON; family "unknown" when it cannot be
/// read (the note says why).
ContextDifficulty DeriveDifficultyFromJson(const std::string& name, const std::string& spec_json);

}  // namespace tracer::analysis
