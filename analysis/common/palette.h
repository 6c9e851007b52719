#pragma once
// How a condition is drawn, decided by its role (core/records/role.h): the
// Fixed baseline, Balanced and each objective's anchor keep one colour, line
// dash and marker in every figure and table, whatever the conditions are
// named; conditions without a role take the spare colours in spec order.
// Colours are Okabe & Ito's (2008, "Color Universal Design"), safe for the
// common colour-vision deficiencies; a marker shape and a dash go with
// each, so colour is never the only cue.

#include <map>
#include <string>
#include <vector>

#include "core/records/role.h"

namespace tracer::analysis {

struct Study;

class ConditionPalette {
 public:
  ConditionPalette() = default;
  ConditionPalette(std::vector<std::string> conditions, std::map<std::string, Role> roles);
  /// The study's conditions in spec order, with their roles.
  explicit ConditionPalette(const Study& study);

  std::string Colour(const std::string& condition) const;
  /// stroke-dasharray of the condition's lines ("" = solid).
  std::string Dash(const std::string& condition) const;
  /// Index of the condition's marker shape (fig::MarkerPath).
  int Shape(const std::string& condition) const;
  Role RoleOf(const std::string& condition) const;

 private:
  // Position among the conditions without a role (spare colours, shapes).
  int SpareIndex(const std::string& condition) const;
  std::vector<std::string> conditions_;
  std::map<std::string, Role> roles_;
};

}  // namespace tracer::analysis
