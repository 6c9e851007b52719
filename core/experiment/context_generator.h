#pragma once
// Context generators (docs/spec_format.md, "Context generators"): a spec may
// declare, beside or instead of written contexts, families of contexts whose
// parameters are drawn from stated distributions —
//
//   "context_generators": [
//     {"family": "slope", "count": 10,
//      "sample": {"terrain/slope_rad": {"uniform": [-0.32, 0.32]}}},
//     {"family": "friction", "name": "ice", "count": 4,
//      "sample": {"friction": {"log_uniform": [0.12, 0.3]}}}]
//
// expanded, before the spec is hashed, into written contexts named
// <name>_1 … <name>_<count> (name defaults to the family) and appended to
// "contexts"; the key itself is removed. Every draw comes from SplitMix64
// seeded by the experiment seed and the generator's name, so the same spec
// gives the same contexts on every machine, and a generated context is
// stored, run and reported exactly as a written one (a spec that writes the
// expanded contexts out has the same hash). Each context also gets its own
// terrain seed, drawn unless "terrain/seed" is sampled.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/error.h"

namespace tracer {

/// A context made by a generator, for `tracer validate`'s listing.
struct GeneratedContext {
  std::string generator, name;
  nlohmann::json values;  ///< the drawn parameters, by sample path (and terrain/seed)
};

/// The benchmark families a generator may name, with the terrain type each
/// builds and the parameters it may sample (slash paths into a context).
struct ContextFamily {
  std::string name, terrain_type;
  std::vector<std::string> parameters;
};
const std::vector<ContextFamily>& ContextFamilies();

/// Expands doc["context_generators"] (when present) into doc["contexts"] and
/// erases it. Problems are appended to `issues` at the generator's JSON
/// pointer (an unknown family or parameter, a count below 1, an empty or
/// inverted range, a distribution that is not one of uniform / log_uniform
/// / integer); a generator with a problem adds no context.
std::vector<GeneratedContext> ExpandContextGenerators(nlohmann::json& doc, const std::string& file,
                                                      std::vector<ValidationIssue>* issues);

}  // namespace tracer
