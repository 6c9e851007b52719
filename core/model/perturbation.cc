#include "core/model/perturbation.h"

#include "core/model/portable_random.h"

namespace tracer {

bool StateNoiseSpread::Any() const {
  return position_m > 0 || orientation_rad > 0 || linear_velocity_mps > 0 || angular_velocity_radps > 0 ||
         joint_position_rad > 0 || joint_velocity_radps > 0;
}

bool Perturbation::Any() const { return start_xy_m > 0 || start_yaw_rad > 0 || redraw_terrain || state_noise.Any(); }

void Perturbation::VisitParams(ParamVisitor& v) {
  v.Visit({.name = "start_xy_m", .unit = "m",
           .description = "start x and y drawn uniformly in ±this about the nominal start; the goal stays put",
           .min = 0.0, .max = 2.0},
          start_xy_m);
  v.Visit({.name = "start_yaw_rad", .unit = "rad", .description = "start heading drawn uniformly in ±this",
           .min = 0.0, .max = 3.14159},
          start_yaw_rad);
  v.Visit({.name = "redraw_terrain", .unit = "",
           .description = "a fresh terrain seed per repeat (Perlin field, block heights, roughness overlay)"},
          redraw_terrain);
  v.BeginGroup("state_noise", "standard deviations of Gaussian noise on the state estimate the layers see");
  v.Visit({.name = "position_m", .unit = "m", .description = "trunk position", .min = 0.0, .max = 0.5},
          state_noise.position_m);
  v.Visit({.name = "orientation_rad", .unit = "rad", .description = "trunk orientation (rotation vector)",
           .min = 0.0, .max = 0.5},
          state_noise.orientation_rad);
  v.Visit({.name = "linear_velocity_mps", .unit = "m/s", .description = "trunk linear velocity",
           .min = 0.0, .max = 2.0},
          state_noise.linear_velocity_mps);
  v.Visit({.name = "angular_velocity_radps", .unit = "rad/s", .description = "trunk angular velocity",
           .min = 0.0, .max = 5.0},
          state_noise.angular_velocity_radps);
  v.Visit({.name = "joint_position_rad", .unit = "rad", .description = "joint angles", .min = 0.0, .max = 0.5},
          state_noise.joint_position_rad);
  v.Visit({.name = "joint_velocity_radps", .unit = "rad/s", .description = "joint velocities",
           .min = 0.0, .max = 10.0},
          state_noise.joint_velocity_radps);
  v.EndGroup();
}

std::int64_t PerturbationSeed(std::int64_t experiment_seed, const std::string& context, int repeat) {
  // A different constant from the episode seed's, so the two never coincide.
  const std::uint64_t h = SeedChain(static_cast<std::uint64_t>(experiment_seed) ^ 0x7065727475726221ULL)
                              .Add(context)
                              .Add(static_cast<std::uint64_t>(repeat))
                              .value();
  return static_cast<std::int64_t>(h >> 1);
}

PerturbationDraw DrawPerturbation(const Perturbation& p, std::int64_t seed) {
  SplitMix64 rng(static_cast<std::uint64_t>(seed));
  auto symmetric = [&](double half_width) {
    const double u = rng.Uniform01();  // drawn even for a zero width: a fixed order
    return half_width > 0 ? half_width * (2.0 * u - 1.0) : 0.0;
  };
  PerturbationDraw d;
  d.start_xy_m.x() = symmetric(p.start_xy_m);
  d.start_xy_m.y() = symmetric(p.start_xy_m);
  d.start_yaw_rad = symmetric(p.start_yaw_rad);
  const std::uint64_t terrain = rng.Next();
  d.noise_seed = rng.Next();
  d.redraw_terrain = p.redraw_terrain;
  d.terrain_seed = static_cast<std::int64_t>(terrain >> 12);  // ≤ 2^52: exact as a JSON number
  d.state_noise = p.state_noise;
  return d;
}

double PatchShift_m(const PerturbationDraw& draw, std::size_t index, double spread_m) {
  if (!draw.redraw_terrain || !(spread_m > 0.0)) return 0.0;
  SplitMix64 rng(SeedChain(static_cast<std::uint64_t>(draw.terrain_seed)).Add("patch").Add(index).value());
  return spread_m * (2.0 * rng.Uniform01() - 1.0);
}

}  // namespace tracer
