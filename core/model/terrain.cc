#include "core/model/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/common/range_checker.h"
#include "core/model/perlin_noise.h"
#include "core/model/portable_random.h"

namespace tracer {

namespace {

// 16 M nodes = 128 MB of doubles: far beyond any sensible field, small enough
// that a typo in size or resolution fails loudly instead of swapping.
constexpr double kMaxNodes = 16.0e6;

int NodeCount(double size_m, double spacing_m) {
  return static_cast<int>(std::lround(size_m / spacing_m)) + 1;
}

/// Salts of the seed streams (fixed: they define the fields).
constexpr std::uint64_t kPerlinStream = 0x7e55a1ULL;
constexpr std::uint64_t kBlockStream = 0xb10c5ULL;

constexpr const char* kTypes[] = {"flat", "perlin", "slope", "stairs", "blocks"};

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

/// Perlin field of the perlin family with first-octave amplitude
/// `amplitude_m` sampled at the grid nodes. `add` = false writes it
/// (heights[i] = z, bit for bit the historical perlin field), true adds it
/// to what `heights` holds (the overlay).
void SamplePerlin(const TerrainParams& t, double amplitude_m, int nx, int ny, double h, const Eigen::Vector2d& origin,
                  bool add, std::vector<double>* heights) {
  // Every octave gets its own permutation table and a random lattice offset,
  // all drawn from the seed: otherwise all octaves vanish together at the
  // coarse lattice points (Perlin noise is zero on its lattice) and the seed
  // would only permute, not move, the features.
  const int K = static_cast<int>(t.octaves);
  std::vector<PerlinNoise2D> noise;
  std::vector<double> freq(K), amp(K), off_x(K), off_y(K);
  SplitMix64 rng(MixSeed(static_cast<std::uint64_t>(t.seed), kPerlinStream));
  double wavelength = t.base_wavelength_m;
  double a = amplitude_m;
  for (int k = 0; k < K; ++k) {
    noise.emplace_back(rng.Next());
    freq[k] = 1.0 / wavelength;
    amp[k] = a;
    off_x[k] = 256.0 * rng.Uniform01();
    off_y[k] = 256.0 * rng.Uniform01();
    wavelength /= t.lacunarity;
    a *= t.persistence;
  }
  for (int iy = 0; iy < ny; ++iy) {
    const double y = origin.y() + iy * h;
    for (int ix = 0; ix < nx; ++ix) {
      const double x = origin.x() + ix * h;
      double z = 0.0;
      for (int k = 0; k < K; ++k) z += amp[k] * noise[k](x * freq[k] + off_x[k], y * freq[k] + off_y[k]);
      double& out = (*heights)[static_cast<std::size_t>(iy) * nx + ix];
      if (add) out += z;
      else out = z;
    }
  }
}

}  // namespace

void TerrainParams::VisitParams(ParamVisitor& v) {
  v.Visit({.name = "type", .unit = "",
           .description = "terrain family: flat ground, fractal Perlin noise, slope, stairs or random blocks"},
          type, {std::begin(kTypes), std::end(kTypes)});
  v.Visit({.name = "seed", .unit = "", .description = "seed of the noise and the block heights; changes the field itself",
           .min = 0, .max = 9.007199254740992e15},
          seed);
  v.Visit({.name = "amplitude_m", .unit = "m",
           .description = "perlin: amplitude of the coarsest octave (octave k: amplitude * persistence^k)",
           .min = 0.0, .max = 1.0},
          amplitude_m);
  v.Visit({.name = "base_wavelength_m", .unit = "m",
           .description = "perlin and overlay: wavelength of the coarsest octave", .min = 0.05, .max = 100.0},
          base_wavelength_m);
  v.Visit({.name = "octaves", .unit = "1", .description = "perlin and overlay: number of noise octaves summed",
           .min = 1, .max = 12},
          octaves);
  v.Visit({.name = "persistence", .unit = "1",
           .description = "perlin and overlay: amplitude ratio between successive octaves", .min = 0.0, .max = 1.0},
          persistence);
  v.Visit({.name = "lacunarity", .unit = "1",
           .description = "perlin and overlay: wavelength ratio between successive octaves", .min = 1.0, .max = 8.0},
          lacunarity);
  v.Visit({.name = "size_x_m", .unit = "m", .description = "extent along x, centred on the origin",
           .min = 0.1, .max = 1000.0},
          size_x_m);
  v.Visit({.name = "size_y_m", .unit = "m", .description = "extent along y, centred on the origin",
           .min = 0.1, .max = 1000.0},
          size_y_m);
  v.Visit({.name = "resolution_m", .unit = "m",
           .description = "grid spacing; keep below the foot radius; edges are vertical to within one cell",
           .min = 0.002, .max = 1.0},
          resolution_m);
  v.Visit({.name = "roughness_m", .unit = "m",
           .description = "flat, slope, stairs, blocks: amplitude of a Perlin overlay (0 = none)", .min = 0.0,
           .max = 0.2},
          roughness_m);
  v.Visit({.name = "start_landing_m", .unit = "m",
           .description = "slope, stairs, blocks: features begin at this x; flat ground z = 0 before it",
           .min = 0.35, .max = 500.0},
          start_landing_m);
  v.Visit({.name = "slope_rad", .unit = "rad",
           .description = "slope: incline along +x beyond the landing, positive = uphill", .min = -0.5, .max = 0.5},
          slope_rad);
  v.Visit({.name = "step_height_m", .unit = "m",
           .description = "stairs: rise of every step, negative = down", .min = -0.25, .max = 0.25},
          step_height_m);
  v.Visit({.name = "step_depth_m", .unit = "m", .description = "stairs: tread depth along x", .min = 0.05,
           .max = 5.0},
          step_depth_m);
  v.Visit({.name = "block_height_m", .unit = "m",
           .description = "blocks: block heights uniform in [0, block_height_m) from the seed", .min = 0.0,
           .max = 0.25},
          block_height_m);
  v.Visit({.name = "block_size_m", .unit = "m", .description = "blocks: side of the square block footprint",
           .min = 0.05, .max = 5.0},
          block_size_m);
}

bool TerrainParams::UsesGrid() const { return type != "flat" || roughness_m > 0.0; }

double TerrainParams::BlockHeight_m(std::int64_t i, std::int64_t j) const {
  SplitMix64 g(MixSeed(MixSeed(MixSeed(static_cast<std::uint64_t>(seed), kBlockStream), static_cast<std::uint64_t>(i)),
                       static_cast<std::uint64_t>(j)));
  return block_height_m * g.Uniform01();
}

double TerrainParams::FeatureHeightAt(double x_m, double y_m) const {
  const double d = x_m - start_landing_m;  // distance beyond the landing
  if (type == "flat") return 0.0;
  if (type == "slope") return d >= 0.0 ? d * std::tan(slope_rad) : 0.0;
  if (type == "stairs") return d >= 0.0 ? step_height_m * (std::floor(d / step_depth_m) + 1.0) : 0.0;
  if (type == "blocks") {
    if (d < 0.0) return 0.0;
    return BlockHeight_m(static_cast<std::int64_t>(std::floor(d / block_size_m)),
                         static_cast<std::int64_t>(std::floor(y_m / block_size_m + 0.5)));
  }
  if (type == "perlin") {
    std::vector<double> z(1);
    SamplePerlin(*this, amplitude_m, 1, 1, 1.0, Eigen::Vector2d(x_m, y_m), false, &z);
    return z[0];
  }
  return 0.0;
}

void GroundPatch::VisitParams(ParamVisitor& v) {
  v.Visit({.name = "x_from_m", .unit = "m", .description = "strip start along x (inclusive)", .min = -1e4,
           .max = 1e4, .required = true},
          x_from_m);
  v.Visit({.name = "x_to_m", .unit = "m", .description = "strip end along x (exclusive), > x_from_m", .min = -1e4,
           .max = 1e4, .required = true},
          x_to_m);
  v.Visit({.name = "friction", .unit = "1", .description = "ground friction mu in the strip (null: the context's)",
           .min = 0.0, .max = 5.0},
          friction);
  v.Visit({.name = "contact_stiffness_Npm", .unit = "N/m",
           .description = "contact stiffness in the strip, 0 = rigid (null: the context's)", .min = 0.0, .max = 1e9},
          contact_stiffness_Npm);
  v.Visit({.name = "contact_damping_Nspm", .unit = "N*s/m",
           .description = "contact damping in the strip (null: the context's)", .min = 0.0, .max = 1e8},
          contact_damping_Nspm);
  v.Visit({.name = "x_shift_m", .unit = "m",
           .description = "repeats that redraw the terrain shift the strip by a uniform draw in +-this (0: fixed)",
           .min = 0.0, .max = 1e3},
          x_shift_m);
}

void TerrainContext::VisitParams(ParamVisitor& v) {
  v.Visit({.name = "name", .unit = "", .description = "context label used in reports"}, name, {});
  v.BeginGroup("terrain", "ground geometry");
  terrain.VisitParams(v);
  v.EndGroup();
  v.Visit({.name = "friction", .unit = "1", .description = "ground friction coefficient mu",
           .min = 0.0, .max = 5.0},
          friction);
  v.Visit({.name = "contact_stiffness_Npm", .unit = "N/m",
           .description = "ground contact stiffness; 0 = rigid contact", .min = 0.0, .max = 1e9},
          contact_stiffness_Npm);
  v.Visit({.name = "contact_damping_Nspm", .unit = "N*s/m",
           .description = "ground contact damping (used with a stiffness > 0)", .min = 0.0, .max = 1e8},
          contact_damping_Nspm);
  v.Visit({.name = "payload_kg", .unit = "kg", .description = "extra mass carried by the trunk",
           .min = 0.0, .max = 50.0},
          payload_kg);
  v.VisitObjects({.name = "patches", .unit = "",
                  .description = "strips x_from_m <= x < x_to_m with their own friction, stiffness or damping",
                  .min = 0, .max = 64},
                 patches);
  v.BeginGroup("perturbation", "what differs between the repeats of this context (docs/spec_format.md)");
  perturbation.VisitParams(v);
  v.EndGroup();
}

namespace {
// A start jitter must keep the robot on the map and, where features begin at
// start_landing_m, its feet on the flat landing (0.3 m: the Go2's hips lie
// 0.19 m ahead of the trunk origin, plus a foot's reach).
void ValidatePerturbation(const TerrainContext& c, IssueSink& sink) {
  const TerrainParams& t = c.terrain;
  const double jitter = c.perturbation.start_xy_m;
  if (!(jitter > 0.0)) return;
  const double on_map = 0.5 * std::min(t.size_x_m, t.size_y_m) - 0.5;
  if (t.type != "flat" && jitter > on_map)
    sink.Add("/perturbation/start_xy_m",
             "at most min(size_x_m, size_y_m) / 2 − 0.5 = " + FormatReal(on_map) + " m (the start must lie on the map)",
             FormatReal(jitter));
  const bool has_landing = t.type == "slope" || t.type == "stairs" || t.type == "blocks";
  if (has_landing && jitter > t.start_landing_m - 0.3)
    sink.Add("/perturbation/start_xy_m",
             "at most start_landing_m − 0.3 = " + FormatReal(t.start_landing_m - 0.3) +
                 " m (the feet must start on the flat landing)",
             FormatReal(jitter));
}
}  // namespace

void TerrainContext::Validate(const std::string& file, const std::string& base_pointer,
                              std::vector<ValidationIssue>* issues) const {
  IssueSink sink(file, base_pointer, issues);
  {
    TerrainContext copy = *this;  // the visitor interface is non-const
    RangeChecker ranges(&sink);
    copy.VisitParams(ranges);
  }
  const TerrainParams& t = terrain;
  const TerrainParams defaults;

  // A parameter of another family is a mistake (often a forgotten "type":
  // the default type is perlin), not something to ignore silently.
  struct FamilyParam {
    const char* key;
    double value, default_value;
    std::vector<std::string> used_by;
  };
  const FamilyParam family_params[] = {
      {"amplitude_m", t.amplitude_m, defaults.amplitude_m, {"perlin"}},
      {"start_landing_m", t.start_landing_m, defaults.start_landing_m, {"slope", "stairs", "blocks"}},
      {"slope_rad", t.slope_rad, defaults.slope_rad, {"slope"}},
      {"step_height_m", t.step_height_m, defaults.step_height_m, {"stairs"}},
      {"step_depth_m", t.step_depth_m, defaults.step_depth_m, {"stairs"}},
      {"block_height_m", t.block_height_m, defaults.block_height_m, {"blocks"}},
      {"block_size_m", t.block_size_m, defaults.block_size_m, {"blocks"}},
  };
  for (const FamilyParam& p : family_params) {
    if (std::find(p.used_by.begin(), p.used_by.end(), t.type) != p.used_by.end()) continue;
    if (p.value == p.default_value) continue;
    std::string users;
    for (const auto& u : p.used_by) users += (users.empty() ? "" : ", ") + Quoted(u);
    sink.Add(std::string("/terrain/") + p.key,
             "its default " + FormatReal(p.default_value) + " (" + p.key + " is used by type " + users + " only)",
             FormatReal(p.value) + " with type " + Quoted(t.type),
             "remove the key; a context overriding context_defaults can set it to null");
  }
  if (t.type == "perlin" && t.roughness_m != 0.0) {
    sink.Add("/terrain/roughness_m", "0 with type \"perlin\" (the overlay would be the same field: raise amplitude_m)",
             FormatReal(t.roughness_m));
  }

  if (t.UsesGrid()) {
    if (!(t.resolution_m > 0.0)) {
      sink.Add("/terrain/resolution_m", "a grid spacing > 0 m", FormatReal(t.resolution_m));
    } else {
      bool sized = true;
      for (const auto& [key, size] : {std::pair<const char*, double>{"size_x_m", t.size_x_m}, {"size_y_m", t.size_y_m}}) {
        if (!(size >= 2.0 * t.resolution_m)) {
          sink.Add(std::string("/terrain/") + key,
                   "at least two grid cells (>= 2 * resolution_m = " + FormatReal(2.0 * t.resolution_m) + " m)",
                   FormatReal(size));
          sized = false;
        }
      }
      const double nodes = static_cast<double>(NodeCount(t.size_x_m, t.resolution_m)) *
                           static_cast<double>(NodeCount(t.size_y_m, t.resolution_m));
      if (sized && nodes > kMaxNodes) {
        sink.Add("/terrain/resolution_m",
                 "a grid of at most " + FormatReal(kMaxNodes) + " nodes (check size_x_m, size_y_m and resolution_m)",
                 FormatReal(nodes) + " nodes, which exceeds the limit");
      }
      if (t.type == "stairs" && !(t.step_depth_m >= 2.0 * t.resolution_m)) {
        sink.Add("/terrain/step_depth_m",
                 "a tread of at least two grid cells (>= 2 * resolution_m = " + FormatReal(2.0 * t.resolution_m) +
                     " m)",
                 FormatReal(t.step_depth_m));
      }
      if (t.type == "blocks" && !(t.block_size_m >= 2.0 * t.resolution_m)) {
        sink.Add("/terrain/block_size_m",
                 "a block of at least two grid cells (>= 2 * resolution_m = " + FormatReal(2.0 * t.resolution_m) +
                     " m)",
                 FormatReal(t.block_size_m));
      }
    }
    if ((t.type == "slope" || t.type == "stairs" || t.type == "blocks") && !(t.start_landing_m < 0.5 * t.size_x_m)) {
      sink.Add("/terrain/start_landing_m",
               "less than size_x_m / 2 = " + FormatReal(0.5 * t.size_x_m) + " m (the features must lie on the grid)",
               FormatReal(t.start_landing_m));
    }
  }

  ValidatePerturbation(*this, sink);

  if (contact_damping_Nspm > 0.0 && !(contact_stiffness_Npm > 0.0)) {
    sink.Add("/contact_damping_Nspm", "0 while contact_stiffness_Npm is 0 (rigid contact ignores damping)",
             FormatReal(contact_damping_Nspm), "set contact_stiffness_Npm > 0 or remove the damping");
  }

  // Patches: a proper strip, an override, damping only with stiffness, no
  // overlaps (checked in x order, reported at the later patch).
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const GroundPatch& p = patches[i];
    const std::string at = "/patches/" + std::to_string(i);
    if (!std::isfinite(p.x_from_m) || !std::isfinite(p.x_to_m)) continue;  // reported by the range check
    if (!(p.x_to_m > p.x_from_m)) {
      sink.Add(at + "/x_to_m", "a strip end > x_from_m = " + FormatReal(p.x_from_m) + " m", FormatReal(p.x_to_m));
      continue;
    }
    if (std::isnan(p.friction) && std::isnan(p.contact_stiffness_Npm) && std::isnan(p.contact_damping_Nspm)) {
      sink.Add(at, "at least one of friction, contact_stiffness_Npm, contact_damping_Nspm",
               "a patch that changes nothing");
    }
    const double k = std::isnan(p.contact_stiffness_Npm) ? contact_stiffness_Npm : p.contact_stiffness_Npm;
    if (!std::isnan(p.contact_damping_Nspm) && p.contact_damping_Nspm > 0.0 && !(k > 0.0)) {
      sink.Add(at + "/contact_damping_Nspm", "0 while the strip's contact_stiffness_Npm is 0 (rigid contact ignores damping)",
               FormatReal(p.contact_damping_Nspm), "give the patch a contact_stiffness_Npm > 0");
    }
    if (p.x_shift_m > 0.0 && !perturbation.redraw_terrain) {
      sink.Add(at + "/x_shift_m", "0 unless the context's perturbation.redraw_terrain is true (only a repeat that "
               "redraws the terrain moves the strip)", FormatReal(p.x_shift_m));
    }
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return patches[a].x_from_m < patches[b].x_from_m; });
  // Shifted strips may not overlap either, whatever the draw: the farthest
  // the earlier one can reach against the nearest the later one can start.
  for (std::size_t k = 1; k < order.size(); ++k) {
    const GroundPatch& prev = patches[order[k - 1]];
    const GroundPatch& cur = patches[order[k]];
    const double reach = prev.x_to_m + prev.x_shift_m + cur.x_shift_m;
    if (cur.x_from_m < reach) {
      const bool shifted = prev.x_shift_m + cur.x_shift_m > 0.0;
      sink.Add("/patches/" + std::to_string(order[k]) + "/x_from_m",
               "a strip not overlapping patch " + std::to_string(order[k - 1]) + " [" + FormatReal(prev.x_from_m) +
                   ", " + FormatReal(prev.x_to_m) + ") m" + (shifted ? " under any shift of either" : "") +
                   ", i.e. >= " + FormatReal(reach),
               FormatReal(cur.x_from_m));
    }
  }
}

void TerrainContext::Validate() const {
  std::vector<ValidationIssue> issues;
  Validate("context '" + name + "'", "", &issues);
  if (!issues.empty()) throw ValidationError(std::move(issues));
}

ContextFeatures TerrainContext::Features() const {
  ContextFeatures f;
  f.name = name;
  f.terrain_amplitude_m = terrain.type == "perlin" ? terrain.amplitude_m : terrain.roughness_m;
  f.friction = friction;
  f.payload_kg = payload_kg;
  f.compliant_ground = contact_stiffness_Npm > 0.0;
  f.min_friction = friction;
  f.max_compliance_m_per_N = contact_stiffness_Npm > 0.0 ? 1.0 / contact_stiffness_Npm : 0.0;
  for (const GroundStrip& strip : GroundStrips()) {
    f.min_friction = std::min(f.min_friction, strip.material.friction);
    if (strip.material.contact_stiffness_Npm > 0.0)
      f.max_compliance_m_per_N = std::max(f.max_compliance_m_per_N, 1.0 / strip.material.contact_stiffness_Npm);
  }
  return f;
}

GroundMaterial TerrainContext::BaseGround() const {
  return GroundMaterial{friction, contact_stiffness_Npm, contact_damping_Nspm};
}

namespace {
GroundMaterial Resolve(const GroundMaterial& base, const GroundPatch& p) {
  GroundMaterial m = base;
  if (!std::isnan(p.friction)) m.friction = p.friction;
  if (!std::isnan(p.contact_stiffness_Npm)) m.contact_stiffness_Npm = p.contact_stiffness_Npm;
  if (!std::isnan(p.contact_damping_Nspm)) m.contact_damping_Nspm = p.contact_damping_Nspm;
  return m;
}
}  // namespace

GroundMaterial TerrainContext::GroundAt(double x_m, double /*y_m*/) const {
  for (const GroundPatch& p : patches) {
    if (p.Contains(x_m)) return Resolve(BaseGround(), p);
  }
  return BaseGround();
}

std::vector<GroundStrip> TerrainContext::GroundStrips() const {
  std::vector<GroundStrip> out;
  for (const GroundPatch& p : patches) out.push_back(GroundStrip{p.x_from_m, p.x_to_m, Resolve(BaseGround(), p)});
  std::stable_sort(out.begin(), out.end(),
                   [](const GroundStrip& a, const GroundStrip& b) { return a.x_from_m < b.x_from_m; });
  return out;
}

double StaticSinkageBound_m(const GroundMaterial& ground, double total_mass_kg, const SinkageBoundOptions& o) {
  if (ground.rigid()) return 0.0;
  const int feet = std::max(1, o.min_support_feet);
  return o.safety_factor * total_mass_kg * o.gravity_mps2 / (ground.contact_stiffness_Npm * feet);
}

double TerrainContext::StaticSinkageBoundAt_m(double x_m, double y_m, double total_mass_kg,
                                              const SinkageBoundOptions& options) const {
  return StaticSinkageBound_m(GroundAt(x_m, y_m), total_mass_kg, options);
}

double TerrainContext::MaxStaticSinkageBound_m(double total_mass_kg, const SinkageBoundOptions& options) const {
  double b = StaticSinkageBound_m(BaseGround(), total_mass_kg, options);
  for (const GroundStrip& s : GroundStrips()) b = std::max(b, StaticSinkageBound_m(s.material, total_mass_kg, options));
  return b;
}

// ---------------------------------------------------------------------------

TerrainMap TerrainMap::Flat() {
  TerrainMap m(2, 2, 1.0, Eigen::Vector2d(-0.5, -0.5), std::vector<double>(4, 0.0));
  m.flat_ = true;
  return m;
}

TerrainMap::TerrainMap(int nx, int ny, double spacing_m, const Eigen::Vector2d& origin_W_m,
                       std::vector<double> heights_m)
    : nx_(nx), ny_(ny), spacing_m_(spacing_m), origin_W_m_(origin_W_m), heights_m_(std::move(heights_m)) {
  std::ostringstream os;
  if (nx < 2 || ny < 2) {
    os << "terrain grid: need at least 2 x 2 nodes, found " << nx << " x " << ny;
  } else if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    os << "terrain grid: spacing must be > 0, found " << spacing_m;
  } else if (heights_m_.size() != static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)) {
    os << "terrain grid: expected " << nx * ny << " heights, found " << heights_m_.size();
  } else if (!origin_W_m.allFinite()) {
    os << "terrain grid: origin must be finite";
  } else {
    for (double h : heights_m_) {
      if (!std::isfinite(h)) {
        os << "terrain grid: non-finite height";
        break;
      }
    }
  }
  if (!os.str().empty()) throw InputError(os.str());
  UpdateRange();
}

void TerrainMap::UpdateRange() {
  const auto [lo, hi] = std::minmax_element(heights_m_.begin(), heights_m_.end());
  min_h_ = *lo;
  max_h_ = *hi;
}

TerrainMap TerrainMap::FromContext(const TerrainContext& context) {
  context.Validate();
  const TerrainParams& t = context.terrain;
  if (!t.UsesGrid()) return Flat();

  const int nx = NodeCount(t.size_x_m, t.resolution_m);
  const int ny = NodeCount(t.size_y_m, t.resolution_m);
  const double h = t.resolution_m;
  const Eigen::Vector2d origin(-0.5 * (nx - 1) * h, -0.5 * (ny - 1) * h);
  std::vector<double> heights(static_cast<std::size_t>(nx) * ny, 0.0);
  if (t.type == "perlin") {
    // Exactly the historical perlin field (golden values in the tests).
    SamplePerlin(t, t.amplitude_m, nx, ny, h, origin, /*add=*/false, &heights);
  } else {
    if (t.type != "flat") {
      for (int iy = 0; iy < ny; ++iy) {
        const double y = origin.y() + iy * h;
        for (int ix = 0; ix < nx; ++ix) {
          heights[static_cast<std::size_t>(iy) * nx + ix] = t.FeatureHeightAt(origin.x() + ix * h, y);
        }
      }
    }
    if (t.roughness_m > 0.0) SamplePerlin(t, t.roughness_m, nx, ny, h, origin, /*add=*/true, &heights);
  }
  return TerrainMap(nx, ny, h, origin, std::move(heights));
}

Eigen::Vector2d TerrainMap::max_corner_W_m() const {
  return origin_W_m_ + spacing_m_ * Eigen::Vector2d(nx_ - 1, ny_ - 1);
}

bool TerrainMap::Contains(double x_m, double y_m) const {
  if (flat_) return true;
  const Eigen::Vector2d hi = max_corner_W_m();
  return x_m >= origin_W_m_.x() && x_m <= hi.x() && y_m >= origin_W_m_.y() && y_m <= hi.y();
}

void TerrainMap::Locate(double x_m, double y_m, int* ix, int* iy, double* u, double* v) const {
  const double gx = std::clamp((x_m - origin_W_m_.x()) / spacing_m_, 0.0, static_cast<double>(nx_ - 1));
  const double gy = std::clamp((y_m - origin_W_m_.y()) / spacing_m_, 0.0, static_cast<double>(ny_ - 1));
  *ix = std::min(static_cast<int>(gx), nx_ - 2);
  *iy = std::min(static_cast<int>(gy), ny_ - 2);
  *u = gx - *ix;
  *v = gy - *iy;
}

double TerrainMap::HeightAt(double x_m, double y_m) const {
  if (flat_) return 0.0;
  int ix, iy;
  double u, v;
  Locate(x_m, y_m, &ix, &iy, &u, &v);
  const double h00 = NodeHeight(ix, iy), h10 = NodeHeight(ix + 1, iy);
  const double h01 = NodeHeight(ix, iy + 1), h11 = NodeHeight(ix + 1, iy + 1);
  // Bullet (flipQuadEdges = false): triangles (00, 01, 10) and (10, 01, 11).
  if (u + v <= 1.0) return h00 + u * (h10 - h00) + v * (h01 - h00);
  return h11 + (1.0 - u) * (h01 - h11) + (1.0 - v) * (h10 - h11);
}

Eigen::Vector3d TerrainMap::NormalAt(double x_m, double y_m) const {
  if (flat_) return Eigen::Vector3d::UnitZ();
  int ix, iy;
  double u, v;
  Locate(x_m, y_m, &ix, &iy, &u, &v);
  const double h00 = NodeHeight(ix, iy), h10 = NodeHeight(ix + 1, iy);
  const double h01 = NodeHeight(ix, iy + 1), h11 = NodeHeight(ix + 1, iy + 1);
  double dzdx, dzdy;
  if (u + v <= 1.0) {
    dzdx = (h10 - h00) / spacing_m_;
    dzdy = (h01 - h00) / spacing_m_;
  } else {
    dzdx = (h11 - h01) / spacing_m_;
    dzdy = (h11 - h10) / spacing_m_;
  }
  return Eigen::Vector3d(-dzdx, -dzdy, 1.0).normalized();
}

}  // namespace tracer
