#include "analysis/common/palette.h"

#include <algorithm>
#include <array>

#include "analysis/common/cells.h"

namespace tracer::analysis {

namespace {

struct RoleStyle {
  Role role;
  const char* colour;
  const char* dash;
  int shape;
};

constexpr std::array<RoleStyle, 5> kRoleStyles = {{{Role::kFixed, "#000000", "7 3", 0},
                                                   {Role::kBalanced, "#0072B2", "", 1},
                                                   {Role::kMotion, "#D55E00", "10 3 2 3", 2},
                                                   {Role::kStability, "#009E73", "3 2", 3},
                                                   {Role::kEnergy, "#E69F00", "12 4", 4}}};
constexpr std::array<const char*, 4> kSpareColours = {"#56B4E9", "#CC79A7", "#F0E442", "#999999"};

const RoleStyle* StyleOf(Role r) {
  for (const RoleStyle& s : kRoleStyles)
    if (s.role == r) return &s;
  return nullptr;
}

}  // namespace

ConditionPalette::ConditionPalette(std::vector<std::string> conditions, std::map<std::string, Role> roles)
    : conditions_(std::move(conditions)), roles_(std::move(roles)) {}

ConditionPalette::ConditionPalette(const Study& study) : ConditionPalette(study.conditions, study.role_of) {}

Role ConditionPalette::RoleOf(const std::string& condition) const {
  const auto it = roles_.find(condition);
  return it == roles_.end() ? Role::kNone : it->second;
}

int ConditionPalette::SpareIndex(const std::string& condition) const {
  int spare = 0;
  for (const std::string& k : conditions_) {
    if (k == condition) return spare;
    if (StyleOf(RoleOf(k)) == nullptr) ++spare;
  }
  return spare;
}

std::string ConditionPalette::Colour(const std::string& condition) const {
  if (const RoleStyle* s = StyleOf(RoleOf(condition))) return s->colour;
  return kSpareColours[static_cast<std::size_t>(SpareIndex(condition)) % kSpareColours.size()];
}

std::string ConditionPalette::Dash(const std::string& condition) const {
  const RoleStyle* s = StyleOf(RoleOf(condition));
  return s != nullptr ? s->dash : "";
}

int ConditionPalette::Shape(const std::string& condition) const {
  if (const RoleStyle* s = StyleOf(RoleOf(condition))) return s->shape;
  return static_cast<int>(kRoleStyles.size()) + SpareIndex(condition);
}

}  // namespace tracer::analysis
