#include "core/records/role.h"

namespace tracer {

namespace {

struct RoleRow {
  Role role;
  const char* name;
  const char* objective;
};

constexpr std::array<RoleRow, 6> kRoles = {{{Role::kNone, "", ""},
                                            {Role::kFixed, "fixed", ""},
                                            {Role::kBalanced, "balanced", ""},
                                            {Role::kMotion, "anchor:motion", "motion"},
                                            {Role::kStability, "anchor:stability", "stability"},
                                            {Role::kEnergy, "anchor:energy", "energy"}}};

}  // namespace

std::string RoleName(Role r) {
  for (const RoleRow& row : kRoles)
    if (row.role == r) return row.name;
  return "";
}

std::optional<Role> ParseRole(std::string_view name) {
  for (const RoleRow& row : kRoles)
    if (name == row.name) return row.role;
  return std::nullopt;
}

std::vector<std::string> RoleNames() {
  std::vector<std::string> out;
  for (const RoleRow& row : kRoles)
    if (row.role != Role::kNone) out.emplace_back(row.name);
  return out;
}

std::vector<std::string> ObjectiveNames() {
  std::vector<std::string> out;
  for (Role r : kObjectiveAnchors) out.push_back(ObjectiveOf(r));
  return out;
}

std::string ObjectiveOf(Role r) {
  for (const RoleRow& row : kRoles)
    if (row.role == r) return row.objective;
  return "";
}

}  // namespace tracer
