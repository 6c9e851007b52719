#pragma once
// Perturbed repeats: what differs between the repeats of one (context,
// condition) cell. A context's `perturbation` block (usually given once in
// `context_defaults`) declares the spread; each repeat draws its own values
// from a seed derived from (experiment seed, context, repeat) — not from the
// condition, so every condition of one repeat meets the same start pose,
// terrain and sensor noise and comparisons stay paired. All zero (the
// default, and a spec without the block): every repeat is today's episode.

#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/common/param.h"

namespace tracer {

/// Standard deviations of the Gaussian noise on the state estimate
/// (sim::StateNoiseOptions gets them); 0 = exact.
struct StateNoiseSpread {
  double position_m = 0.0;
  double orientation_rad = 0.0;
  double linear_velocity_mps = 0.0;
  double angular_velocity_radps = 0.0;
  double joint_position_rad = 0.0;
  double joint_velocity_radps = 0.0;

  bool Any() const;
};

/// The spread a context's repeats are drawn from.
struct Perturbation {
  double start_xy_m = 0.0;     ///< start x and y uniform in ±this about the nominal start (the origin)
  double start_yaw_rad = 0.0;  ///< start heading uniform in ±this
  /// A fresh terrain seed per repeat: a new Perlin field, new block heights
  /// and a new roughness overlay, every other terrain parameter kept.
  bool redraw_terrain = false;
  StateNoiseSpread state_noise;

  void VisitParams(ParamVisitor& v);
  /// True when any repeat differs from the unperturbed episode.
  bool Any() const;
};

/// One repeat's draw from a Perturbation.
struct PerturbationDraw {
  Eigen::Vector2d start_xy_m = Eigen::Vector2d::Zero();
  double start_yaw_rad = 0.0;
  bool redraw_terrain = false;
  std::int64_t terrain_seed = 0;       ///< used when redraw_terrain
  std::uint64_t noise_seed = 0;        ///< the state-noise sequence's seed
  StateNoiseSpread state_noise;
};

/// The seed of a repeat's perturbation: from the experiment seed, the
/// context's name and the repeat index only.
std::int64_t PerturbationSeed(std::int64_t experiment_seed, const std::string& context, int repeat);

/// The repeat's values. Draws in a fixed order whatever is enabled, so that
/// enabling one kind of perturbation does not change another's values; a
/// zero spread gives exactly the nominal value.
PerturbationDraw DrawPerturbation(const Perturbation& p, std::int64_t seed);

/// How far a repeat moves patch `index` whose position is given as the range
/// ±`spread_m` (GroundPatch::x_shift_m): uniform in [−spread_m, spread_m],
/// from the repeat's terrain seed and the patch's index only (drawn apart
/// from DrawPerturbation's sequence, so a range on one patch changes no other
/// value of the repeat). 0 when the draw keeps the terrain or the spread is 0.
double PatchShift_m(const PerturbationDraw& draw, std::size_t index, double spread_m);

}  // namespace tracer
