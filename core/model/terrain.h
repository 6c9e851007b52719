#pragma once
// Terrain context c (the JSON object of one context in a spec) and the height
// map built from it. The simulator hands Bullet the very buffer a TerrainMap
// holds, and TerrainMap::HeightAt/NormalAt interpolate exactly the triangles
// Bullet's btHeightfieldTerrainShape builds from it, so a controller's terrain
// queries agree with the physics to rounding.
//
// Frames: W = world, z up. The grid is axis-aligned in W.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/common/constants.h"
#include "core/common/error.h"
#include "core/common/param.h"
#include "core/layers/messages.h"
#include "core/model/perturbation.h"

namespace tracer {

/// Parameters of the height field (JSON group "terrain"). One family per
/// `type`, each with a difficulty parameter (docs/simulation.md section 3):
///
///   flat    z = 0 (an unbounded plane)
///   perlin  fractal Perlin noise, difficulty amplitude_m
///   slope   z = (x - L) tan(slope_rad) for x >= L, difficulty slope_rad
///   stairs  risers at x = L + k step_depth_m, each step_height_m high
///   blocks  square blocks of block_size_m, heights uniform in [0, block_height_m]
///
/// with L = start_landing_m: slope, stairs and blocks are flat (z = 0) for
/// x < L, the landing the robot starts on (it starts at the origin facing +x,
/// the task direction). Every type but perlin adds an optional Perlin overlay
/// of amplitude roughness_m (shape: base_wavelength_m, octaves, persistence,
/// lacunarity; same seed stream as the perlin family). A parameter used only
/// by other families must keep its default (Validate says so otherwise);
/// the grid and noise-shape parameters are ignored where unused.
struct TerrainParams {
  std::string type = "perlin";  ///< "flat" | "perlin" | "slope" | "stairs" | "blocks"
  std::int64_t seed = 0;        ///< changes the noise itself (every permutation table and offset) and the blocks
  /// Amplitude of the first (coarsest) octave; octave k has amplitude
  /// amplitude_m * persistence^k. With the defaults the field's
  /// peak-to-trough over 10 m x 10 m is 0.06-0.10 m (see docs/simulation.md).
  double amplitude_m = 0.035;
  double base_wavelength_m = 2.0;  ///< wavelength of the first octave
  std::int64_t octaves = 4;
  double persistence = 0.55;       ///< amplitude ratio between successive octaves
  double lacunarity = 2.5;         ///< wavelength ratio between successive octaves
  double size_x_m = 10.0;          ///< extent along x, centred on the origin
  double size_y_m = 10.0;          ///< extent along y, centred on the origin
  /// Grid spacing. Keep it below the foot radius: the sphere-vs-triangle
  /// contact is then smooth, and small objects do not fall between vertices.
  /// Step and block edges are vertical only to within one grid cell.
  double resolution_m = 0.02;

  /// Perlin overlay amplitude for flat, slope, stairs and blocks (0 = none).
  /// The overlay is the field the perlin family would build with
  /// amplitude_m = roughness_m. Not allowed with type perlin.
  double roughness_m = 0.0;
  /// slope, stairs, blocks: their features begin at x = start_landing_m; the
  /// ground for x < start_landing_m - resolution_m is flat at z = 0 (the
  /// first edge is a ramp across one cell). At least 0.35 m, so the landing
  /// under the start covers x in [-0.33, 0.33] m or more.
  double start_landing_m = 0.5;
  double slope_rad = 0.0;       ///< slope: incline along +x, positive = uphill
  double step_height_m = 0.0;   ///< stairs: rise of every step, negative = down
  double step_depth_m = 0.3;    ///< stairs: tread depth along x
  double block_height_m = 0.0;  ///< blocks: heights uniform in [0, block_height_m)
  double block_size_m = 0.3;    ///< blocks: side of the square footprint

  void VisitParams(ParamVisitor& v);

  /// False only for a flat type without overlay (an unbounded plane).
  bool UsesGrid() const;

  /// The family's closed-form height at (x, y), without the overlay: what
  /// the grid samples at its nodes (between nodes the grid interpolates, so
  /// a step or block edge becomes a ramp across one cell). Perlin: the noise
  /// sum. Does not validate.
  double FeatureHeightAt(double x_m, double y_m) const;

  /// blocks: height of block (i, j), i.e. the block covering
  /// x in [L + i s, L + (i + 1) s) and y in [(j - 1/2) s, (j + 1/2) s) with
  /// L = start_landing_m, s = block_size_m (i >= 0). A pure function of
  /// (seed, i, j) and block_height_m.
  double BlockHeight_m(std::int64_t i, std::int64_t j) const;
};

/// Contact properties of the ground at a point.
struct GroundMaterial {
  double friction = 1.0;               ///< μ (robot links use 1, Bullet multiplies)
  double contact_stiffness_Npm = 0.0;  ///< 0 = rigid contact
  double contact_damping_Nspm = 0.0;   ///< used with a stiffness > 0
  bool rigid() const { return !(contact_stiffness_Npm > 0.0); }
  bool operator==(const GroundMaterial&) const = default;
};

/// One element of the context's "patches": the strip x_from_m <= x < x_to_m
/// (all y) whose ground overrides the context's friction, stiffness and/or
/// damping, e.g. an ice or mud patch mid-path. A NaN member was not given:
/// the context's value applies there (listings show it as null).
struct GroundPatch {
  double x_from_m = std::numeric_limits<double>::quiet_NaN();  ///< required
  double x_to_m = std::numeric_limits<double>::quiet_NaN();    ///< required, > x_from_m
  double friction = std::numeric_limits<double>::quiet_NaN();
  double contact_stiffness_Npm = std::numeric_limits<double>::quiet_NaN();
  double contact_damping_Nspm = std::numeric_limits<double>::quiet_NaN();
  /// The strip's position as a range: a repeat that redraws the terrain
  /// (perturbation.redraw_terrain) shifts both ends by one uniform draw in
  /// ±this (PatchShift_m); 0 = the strip stays where it is given.
  double x_shift_m = 0.0;

  void VisitParams(ParamVisitor& v);
  bool Contains(double x_m) const { return x_m >= x_from_m && x_m < x_to_m; }
};

/// A patch resolved against its context: where, and the full material there.
struct GroundStrip {
  double x_from_m = 0.0;
  double x_to_m = 0.0;
  GroundMaterial material;
};

/// How StaticSinkageBound_m turns a weight into a sinkage bound.
struct SinkageBoundOptions {
  /// Fewest feet assumed to share the weight (a trot has two in stance).
  int min_support_feet = 2;
  /// Multiplies the static figure: dynamic load peaks during a gait.
  double safety_factor = 2.0;
  double gravity_mps2 = kGravity_mps2;
};

/// Upper bound on how far a foot legitimately sinks below the rigid surface
/// of `ground` under the weight of a robot of `total_mass_kg` (payload
/// included): safety_factor * m g / (k * min_support_feet), 0 for rigid
/// ground. Bullet's contact spring is k per foot-ground contact (see
/// docs/simulation.md, "Compliance"), so a foot carrying F sinks F / k.
double StaticSinkageBound_m(const GroundMaterial& ground, double total_mass_kg,
                            const SinkageBoundOptions& options = {});

/// One terrain context c: ground geometry, friction, compliance and payload.
struct TerrainContext {
  std::string name;  ///< label used in reports, e.g. "heldout_3"
  TerrainParams terrain;
  /// Ground friction coefficient. Bullet multiplies the two bodies'
  /// coefficients; robot links use 1, so this is the contact's μ.
  double friction = 1.0;
  /// Ground compliance. 0 = rigid contact (the default). When > 0 the contact
  /// behaves as a spring-damper with this stiffness and damping.
  double contact_stiffness_Npm = 0.0;
  double contact_damping_Nspm = 0.0;
  double payload_kg = 0.0;  ///< extra trunk mass (distributed like the trunk)
  /// Strips along x with their own ground material (JSON "patches"; at most
  /// 64, not overlapping).
  std::vector<GroundPatch> patches;
  /// What differs between repeats of this context (core/model/perturbation.h).
  Perturbation perturbation;

  /// Walks every field with unit, description and range; groups: "terrain",
  /// "perturbation"; object array: "patches".
  void VisitParams(ParamVisitor& v);

  /// Range and cross-field checks (the ranges the visitor declares, for
  /// contexts built in code; grid size vs spacing; node budget; parameters of
  /// another terrain family; damping without stiffness; patch extents and
  /// overlaps). Appends one issue per problem; each pointer is
  /// `base_pointer` + the field's pointer inside the context object, e.g.
  /// base "/contexts/3" gives "/contexts/3/terrain/step_depth_m"; `file` is
  /// copied into every issue.
  void Validate(const std::string& file, const std::string& base_pointer,
                std::vector<ValidationIssue>* issues) const;
  /// The same checks; throws ValidationError (an InputError) listing every
  /// problem with pointers relative to the context ("/terrain/step_depth_m")
  /// and file "context '<name>'".
  void Validate() const;

  /// Designer-known descriptors for the Objective layer. terrain_amplitude_m
  /// is amplitude_m for perlin and roughness_m otherwise; friction and
  /// compliance are the context's own (patches are hidden properties: see
  /// GroundAt).
  ContextFeatures Features() const;

  /// The context's own ground (outside every patch).
  GroundMaterial BaseGround() const;
  /// The ground material at (x, y): the patch containing x, else the
  /// context's own. What the physics applies to a contact point there.
  GroundMaterial GroundAt(double x_m, double y_m) const;
  /// The patches resolved to full materials, sorted by x_from_m (drawing,
  /// replay, evaluating an Interaction layer against the hidden property).
  std::vector<GroundStrip> GroundStrips() const;

  /// StaticSinkageBound_m for the ground at (x, y).
  double StaticSinkageBoundAt_m(double x_m, double y_m, double total_mass_kg,
                                const SinkageBoundOptions& options = {}) const;
  /// The largest StaticSinkageBound_m over the context's ground and patches.
  double MaxStaticSinkageBound_m(double total_mass_kg, const SinkageBoundOptions& options = {}) const;
};

/// Regular height grid with Bullet's triangulation. Node (ix, iy) lies at
/// origin_W + (ix, iy) * spacing and holds heights_m()[iy * nx + ix] (x runs
/// fastest: the layout btHeightfieldTerrainShape reads). Each cell is split
/// along the diagonal from (ix+1, iy) to (ix, iy+1): Bullet's default
/// (flipQuadEdges = false, no diamond or zigzag subdivision).
class TerrainMap {
 public:
  /// Unbounded flat ground at z = 0 (a 2 x 2 zero grid for uniformity).
  static TerrainMap Flat();

  /// Builds the field of `context.terrain` (flat without overlay: Flat());
  /// throws ValidationError (an InputError) via Validate().
  static TerrainMap FromContext(const TerrainContext& context);

  /// A grid from explicit data (tests, imported maps). Throws InputError if
  /// nx, ny < 2, spacing <= 0, sizes disagree, or a height is not finite.
  TerrainMap(int nx, int ny, double spacing_m, const Eigen::Vector2d& origin_W_m,
             std::vector<double> heights_m);

  /// Flat ground: HeightAt is 0 everywhere, also outside the grid.
  bool is_flat() const { return flat_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double spacing_m() const { return spacing_m_; }
  /// World position of node (0, 0).
  const Eigen::Vector2d& origin_W_m() const { return origin_W_m_; }
  /// World (x, y) of the far corner node (nx - 1, ny - 1).
  Eigen::Vector2d max_corner_W_m() const;
  const std::vector<double>& heights_m() const { return heights_m_; }
  double NodeHeight(int ix, int iy) const { return heights_m_[static_cast<std::size_t>(iy) * nx_ + ix]; }
  double min_height_m() const { return min_h_; }
  double max_height_m() const { return max_h_; }

  /// True when (x, y) lies on the grid (always true for flat ground).
  bool Contains(double x_m, double y_m) const;

  /// Ground height under (x, y) on Bullet's triangles. Outside the grid the
  /// point is clamped to the nearest edge (physics has no ground there: use
  /// Contains to tell).
  double HeightAt(double x_m, double y_m) const;

  /// Upward unit normal of the triangle under (x, y) (clamped like HeightAt).
  /// On a shared edge the lower-left triangle (ix+iy side) is reported.
  Eigen::Vector3d NormalAt(double x_m, double y_m) const;

 private:
  TerrainMap() = default;
  /// Cell indices and in-cell coordinates (u, v in [0, 1]) of (x, y).
  void Locate(double x_m, double y_m, int* ix, int* iy, double* u, double* v) const;
  void UpdateRange();

  bool flat_ = false;
  int nx_ = 0;
  int ny_ = 0;
  double spacing_m_ = 1.0;
  Eigen::Vector2d origin_W_m_ = Eigen::Vector2d::Zero();
  std::vector<double> heights_m_;
  double min_h_ = 0.0;
  double max_h_ = 0.0;
};

}  // namespace tracer
