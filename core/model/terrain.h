#pragma once
// Terrain context c (the JSON object of one context in a spec) and the height
// map built from it. The simulator hands Bullet the very buffer a TerrainMap
// holds, and TerrainMap::HeightAt/NormalAt interpolate exactly the triangles
// Bullet's btHeightfieldTerrainShape builds from it, so a controller's terrain
// queries agree with the physics to rounding.
//
// Frames: W = world, z up. The grid is axis-aligned in W.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/common/param.h"
#include "core/layers/messages.h"

namespace tracer {

/// Parameters of the height field (JSON group "terrain").
struct TerrainParams {
  std::string type = "perlin";  ///< "flat" | "perlin"
  std::int64_t seed = 0;        ///< changes the noise itself (every permutation table and offset)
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
  double resolution_m = 0.02;

  void VisitParams(ParamVisitor& v);
};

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

  /// Walks every field with unit, description and range; groups: "terrain".
  void VisitParams(ParamVisitor& v);

  /// Cross-field checks the per-field ranges cannot express (grid size vs
  /// spacing, node budget, damping without stiffness). Throws InputError.
  void Validate() const;

  /// Designer-known descriptors for the Objective layer.
  ContextFeatures Features() const;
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

  /// Builds the field of `context.terrain`; throws InputError via Validate().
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
