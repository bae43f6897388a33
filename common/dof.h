// The 22 motion parameters of docs/contracts.md (Table 1 of the paper): names, order and the groups
// the evaluator scores. This is the one vocabulary every layer shares.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace skiskill {

inline constexpr int kNumDofs = 22;

// Canonical order. Readers match columns by name, never by position.
inline constexpr std::array<std::string_view, kNumDofs> kDofNames = {
    "trunk.tx",       "trunk.ty",       "trunk.tz",       "trunk.rx",       "trunk.ry",
    "trunk.rz",       "r_upper_arm.rx", "r_upper_arm.ry", "r_lower_arm.rx", "r_lower_arm.ry",
    "l_upper_arm.rx", "l_upper_arm.ry", "l_lower_arm.rx", "l_lower_arm.ry", "r_upper_leg.rx",
    "r_upper_leg.ry", "r_upper_leg.rz", "r_lower_leg.ry", "l_upper_leg.rx", "l_upper_leg.ry",
    "l_upper_leg.rz", "l_lower_leg.ry"};

// Index of a canonical name in kDofNames, or nullopt.
std::optional<int> DofIndex(std::string_view name);

// Index of a canonical name; throws std::out_of_range for a name that is not one (programming
// error: use DofIndex for user input).
int DofIndexOrDie(std::string_view name);

// True for the three trunk translations (metres), false for rotations (radians).
constexpr bool IsTranslationDof(int dof) { return dof >= 0 && dof < 3; }

// A right/left pair of leg parameters whose velocities the paper correlates (eq. 7).
struct LegPair {
  std::string_view motion;  // "edging", "hip_flexion", "hip_twist", "knee_flexion"
  std::string_view right;   // e.g. "r_upper_leg.rx"
  std::string_view left;    // e.g. "l_upper_leg.rx"
};

inline constexpr std::array<LegPair, 4> kLegPairs = {{
    {"edging", "r_upper_leg.rx", "l_upper_leg.rx"},
    {"hip_flexion", "r_upper_leg.ry", "l_upper_leg.ry"},
    {"hip_twist", "r_upper_leg.rz", "l_upper_leg.rz"},
    {"knee_flexion", "r_lower_leg.ry", "l_lower_leg.ry"},
}};

// The 11 motions whose smoothness the paper scores (eqs. 8-11). They include every DOF of
// kLegPairs, so these are also the parameters the evaluator reads at all.
inline constexpr std::array<std::string_view, 11> kSmoothnessMotions = {
    "r_upper_leg.rx", "r_upper_leg.ry", "r_upper_leg.rz", "r_lower_leg.ry",
    "l_upper_leg.rx", "l_upper_leg.ry", "l_upper_leg.rz", "l_lower_leg.ry",
    "trunk.ty",       "trunk.tz",       "trunk.rz"};

}  // namespace skiskill
