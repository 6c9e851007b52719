#pragma once
// What a condition stands for in a study, declared in the spec ("role") and
// stored with the condition: the Fixed baseline, the Balanced anchor, or the
// anchor of one objective. Reports find conditions by role and print the
// user's name for them, so a study may name its conditions as it likes.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tracer {

enum class Role {
  kNone,      ///< no role: compared only where a report is asked to
  kFixed,     ///< the Fixed baseline (a constant command, paper IV-A)
  kBalanced,  ///< β_bal, the reference every anchor is compared with
  kMotion,    ///< the anchor of the Motion objective (β_M)
  kStability, ///< the anchor of the Stability objective (β_S)
  kEnergy,    ///< the anchor of the Energy objective (β_E)
};

/// The three objectives' anchors, in the order of every 3-vector of weights
/// (ObjectiveIndex).
inline constexpr std::array<Role, 3> kObjectiveAnchors = {Role::kMotion, Role::kStability, Role::kEnergy};
/// Balanced and the three objective anchors: the conditions of the PCA.
inline constexpr std::array<Role, 4> kAnchorRoles = {Role::kBalanced, Role::kMotion, Role::kStability,
                                                     Role::kEnergy};

/// As written in a spec and stored: "", "fixed", "balanced", "anchor:motion",
/// "anchor:stability", "anchor:energy".
std::string RoleName(Role r);
/// The role of that name; nullopt for any other text ("" is kNone).
std::optional<Role> ParseRole(std::string_view name);
/// Every name ParseRole accepts but "", for messages and choices.
std::vector<std::string> RoleNames();
/// "motion", "stability", "energy" for the objective anchors; "" otherwise.
std::string ObjectiveOf(Role r);
/// The three objectives' names, in kObjectiveAnchors order.
std::vector<std::string> ObjectiveNames();

}  // namespace tracer
