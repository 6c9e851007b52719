#include "core/model/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/common/error.h"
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

}  // namespace

void TerrainParams::VisitParams(ParamVisitor& v) {
  v.Visit({.name = "type", .unit = "", .description = "height field: flat ground or fractal Perlin noise"},
          type, {"flat", "perlin"});
  v.Visit({.name = "seed", .unit = "", .description = "noise seed; changes the field itself",
           .min = 0, .max = 9.007199254740992e15},
          seed);
  v.Visit({.name = "amplitude_m", .unit = "m",
           .description = "amplitude of the coarsest octave (octave k: amplitude * persistence^k)",
           .min = 0.0, .max = 1.0},
          amplitude_m);
  v.Visit({.name = "base_wavelength_m", .unit = "m", .description = "wavelength of the coarsest octave",
           .min = 0.05, .max = 100.0},
          base_wavelength_m);
  v.Visit({.name = "octaves", .unit = "1", .description = "number of noise octaves summed",
           .min = 1, .max = 12},
          octaves);
  v.Visit({.name = "persistence", .unit = "1", .description = "amplitude ratio between successive octaves",
           .min = 0.0, .max = 1.0},
          persistence);
  v.Visit({.name = "lacunarity", .unit = "1", .description = "wavelength ratio between successive octaves",
           .min = 1.0, .max = 8.0},
          lacunarity);
  v.Visit({.name = "size_x_m", .unit = "m", .description = "extent along x, centred on the origin",
           .min = 0.1, .max = 1000.0},
          size_x_m);
  v.Visit({.name = "size_y_m", .unit = "m", .description = "extent along y, centred on the origin",
           .min = 0.1, .max = 1000.0},
          size_y_m);
  v.Visit({.name = "resolution_m", .unit = "m",
           .description = "grid spacing; keep below the foot radius", .min = 0.002, .max = 1.0},
          resolution_m);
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
}

void TerrainContext::Validate() const {
  auto fail = [&](const std::string& what) {
    throw InputError("terrain context '" + name + "': " + what);
  };
  const TerrainParams& t = terrain;
  if (t.type != "flat" && t.type != "perlin") fail("terrain.type must be flat or perlin, found " + t.type);
  if (t.type == "perlin") {
    if (!(t.resolution_m > 0.0)) fail("terrain.resolution_m must be > 0");
    if (!(t.size_x_m >= 2.0 * t.resolution_m) || !(t.size_y_m >= 2.0 * t.resolution_m)) {
      fail("terrain.size_x_m and size_y_m must span at least two grid cells");
    }
    const double nodes = static_cast<double>(NodeCount(t.size_x_m, t.resolution_m)) *
                         static_cast<double>(NodeCount(t.size_y_m, t.resolution_m));
    if (nodes > kMaxNodes) {
      std::ostringstream os;
      os << "terrain grid of " << nodes << " nodes exceeds the limit of " << kMaxNodes
         << " (check size and resolution)";
      fail(os.str());
    }
    if (t.octaves < 1) fail("terrain.octaves must be >= 1");
    if (!(t.base_wavelength_m > 0.0)) fail("terrain.base_wavelength_m must be > 0");
  }
  if (contact_damping_Nspm > 0.0 && !(contact_stiffness_Npm > 0.0)) {
    fail("contact_damping_Nspm is set but contact_stiffness_Npm is 0 (rigid contact ignores damping)");
  }
  if (!(friction >= 0.0)) fail("friction must be >= 0");
  if (!(payload_kg >= 0.0)) fail("payload_kg must be >= 0");
}

ContextFeatures TerrainContext::Features() const {
  ContextFeatures f;
  f.name = name;
  f.terrain_amplitude_m = terrain.type == "flat" ? 0.0 : terrain.amplitude_m;
  f.friction = friction;
  f.payload_kg = payload_kg;
  f.compliant_ground = contact_stiffness_Npm > 0.0;
  return f;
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
  if (t.type == "flat") return Flat();

  const int nx = NodeCount(t.size_x_m, t.resolution_m);
  const int ny = NodeCount(t.size_y_m, t.resolution_m);
  const double h = t.resolution_m;
  const Eigen::Vector2d origin(-0.5 * (nx - 1) * h, -0.5 * (ny - 1) * h);

  // Every octave gets its own permutation table and a random lattice offset,
  // all drawn from the seed: otherwise all octaves vanish together at the
  // coarse lattice points (Perlin noise is zero on its lattice) and the seed
  // would only permute, not move, the features.
  const int K = static_cast<int>(t.octaves);
  std::vector<PerlinNoise2D> noise;
  std::vector<double> freq(K), amp(K), off_x(K), off_y(K);
  SplitMix64 rng(MixSeed(static_cast<std::uint64_t>(t.seed), 0x7e55a1ULL));
  double wavelength = t.base_wavelength_m;
  double a = t.amplitude_m;
  for (int k = 0; k < K; ++k) {
    noise.emplace_back(rng.Next());
    freq[k] = 1.0 / wavelength;
    amp[k] = a;
    off_x[k] = 256.0 * rng.Uniform01();
    off_y[k] = 256.0 * rng.Uniform01();
    wavelength /= t.lacunarity;
    a *= t.persistence;
  }
  std::vector<double> heights(static_cast<std::size_t>(nx) * ny);
  for (int iy = 0; iy < ny; ++iy) {
    const double y = origin.y() + iy * h;
    for (int ix = 0; ix < nx; ++ix) {
      const double x = origin.x() + ix * h;
      double z = 0.0;
      for (int k = 0; k < K; ++k) z += amp[k] * noise[k](x * freq[k] + off_x[k], y * freq[k] + off_y[k]);
      heights[static_cast<std::size_t>(iy) * nx + ix] = z;
    }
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
