#pragma once
// Two experiments as one study, so that `tracer report compare` compares a
// condition of one with a condition of the other — a new plugin's run with
// the shipped one — without a combined spec. Contexts are matched by
// content: two contexts are the same when their stored specs are equal
// apart from the name (terrain, ground, payload, perturbation block). The
// repeats of a matched pair are paired by repeat index; they meet the same
// perturbation draws when both experiments have the same seed and context
// names (the draw's seed is derived from those), else only the same spread.

#include <string>
#include <vector>

#include "analysis/common/cells.h"

namespace tracer::analysis {

/// The joined study and what matching left out.
struct JoinedStudy {
  Study study;
  /// The second experiment's conditions as named in the joined study:
  /// "<second experiment>/<condition>" (the name "second" when both
  /// experiments have the same name).
  std::string second_prefix;
  /// Matched contexts as (first's name, second's name), in first's order.
  std::vector<std::pair<std::string, std::string>> matched;
  std::vector<std::string> only_first, only_second;  ///< contexts without a match
};

/// The contexts of `first` that have a content-equal context in `second`
/// (each used once: the one with the same name, else the first unused in
/// order), first's conditions under their own
/// names and second's under the prefix; cells, goal records, roles, η and
/// bounds carried over. Throws InputError when no context matches (naming
/// both experiments) or the two decide at different Δt_HL (their
/// completion-time tie bands would differ).
JoinedStudy JoinStudies(const Study& first, const Study& second);

}  // namespace tracer::analysis
