#pragma once
// The data of one episode replay page (docs/replay.md). RenderReplayPage
// (replay_page.h) writes it as JSON into the page, where the bundled
// three.js app reads it from <script type="application/json"
// id="replay-data">. Field names are the JSON keys; units and frames are in
// the names as elsewhere in TRACER (_m, _s, _N, _W world, _B body; W is
// z-up). Only plain standard types, so any caller can fill it.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tracer::analysis {

/// One terrain material, shown in the page's legend and as the colour of
/// its patches.
struct ReplayMaterial {
  std::string name;
  double friction = 0.0;       ///< Coulomb coefficient μ
  double stiffness_Npm = 0.0;  ///< contact stiffness, N/m
  std::string colour;          ///< "#rrggbb"; empty: the renderer picks one
};

/// The terrain's height grid (possibly downsampled by the caller; see
/// kReplayMaxTerrainNodes). Node (ix, iy) is at
/// (origin_x_m + ix * spacing_m, origin_y_m + iy * spacing_m) with height
/// heights_m[iy * nx + ix] (x fastest). nx = ny = 0: no grid (flat ground
/// at z = 0 is drawn).
struct ReplayTerrain {
  int nx = 0, ny = 0;
  double spacing_m = 0.05;
  double origin_x_m = 0.0, origin_y_m = 0.0;
  std::vector<double> heights_m;         ///< nx * ny
  std::vector<int> material_id;          ///< nx * ny indices into materials; empty: all 0
  std::vector<ReplayMaterial> materials; ///< empty: one grey "ground"
};

/// One foot in one frame.
struct ReplayFoot {
  std::array<double, 3> p_W{};    ///< foot (sphere centre) position, m
  bool contact = false;           ///< in stance
  std::array<double, 3> f_W_N{};  ///< ground reaction force on the foot, N (drawn only in contact)
};

/// The simulated motion, one entry per frame (all vectors of size N; t_s
/// non-decreasing). Every number is written with 5 significant digits.
struct ReplayFrames {
  double dt_s = 0.02;                            ///< nominal frame period (0.02 = 50 Hz)
  std::vector<double> t_s;                       ///< time of each frame, s
  std::vector<std::array<double, 3>> base_p_W;   ///< base link origin, m
  std::vector<std::array<double, 4>> base_q_WB;  ///< base orientation, quaternion (x, y, z, w)
  std::vector<std::vector<double>> q_rad;        ///< joint angles, joint_names order (each of size joint_names.size())
  std::vector<std::array<ReplayFoot, 4>> feet;   ///< FL, FR, RL, RR; empty: no contacts drawn
};

/// One plotted decision quantity: a Θ component ("v_x_mps"), a cost
/// ("c_m", "c_s", "c_e"), "response_error", ...
struct ReplaySeries {
  std::string name;
  std::string unit;                          ///< shown next to the name; may be empty
  std::vector<std::optional<double>> values; ///< one per decision; nullopt (or non-finite): a gap
};

/// The strategy's decisions (every Δt_HL), plotted against time.
struct ReplayDecisions {
  std::vector<double> t_s;  ///< start time of each decision, s
  std::vector<ReplaySeries> series;
};

/// Everything the replay page shows about one episode.
struct ReplayData {
  std::string title;  ///< page title; empty: "Episode <id>: <experiment> / <condition> / <context>"
  std::string experiment, condition, context;
  std::int64_t episode_id = 0;
  std::string outcome;  ///< "goal", "fall", "timeout" or "failed"

  std::string urdf_text;  ///< the robot's URDF file, as text
  /// Mesh files the URDF names, keyed exactly as its filename attributes
  /// ("package://go2_description/meshes/trunk.stl" or "meshes/trunk.stl"),
  /// holding the files' raw bytes (the page gets them base64-encoded). STL,
  /// DAE and OBJ are drawn; links whose meshes are absent are drawn from
  /// their <collision> shapes. May be empty.
  std::map<std::string, std::string> mesh_files;
  std::vector<std::string> joint_names;  ///< order of the angles in frames.q_rad (12 for TRACER's robots)

  ReplayTerrain terrain;
  std::array<double, 2> goal_xy_m{3.0, 0.0};
  double success_radius_m = 0.25;

  ReplayFrames frames;
  ReplayDecisions decisions;
};

/// Recommended upper bound on terrain.nx * terrain.ny (e.g. 256 x 256):
/// about 0.6 MB of JSON and a mesh any laptop draws smoothly. Not enforced;
/// callers downsample larger maps (every k-th node, spacing_m * k).
inline constexpr std::int64_t kReplayMaxTerrainNodes = 256 * 256;

}  // namespace tracer::analysis
