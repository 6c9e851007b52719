#include "synthetic_replay.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace tracer::analysis::testing {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string BoxStl(double sx, double sy, double sz) {
  std::string out(80, ' ');
  out.replace(0, 18, "tracer replay test");  // 80-byte header
  auto put_u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  auto put_f = [&](float v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  put_u32(12);
  const float h[3] = {static_cast<float>(sx / 2), static_cast<float>(sy / 2), static_cast<float>(sz / 2)};
  // Each face: axis a, sign s; two triangles, counter-clockwise seen from outside.
  for (int a = 0; a < 3; ++a) {
    for (int s = -1; s <= 1; s += 2) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      float corner[4][3];
      const int uv[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (int k = 0; k < 4; ++k) {
        corner[k][a] = s * h[a];
        corner[k][b] = uv[k][0] * h[b] * s;
        corner[k][c] = uv[k][1] * h[c];
      }
      static constexpr int kTriangles[2][3] = {{0, 1, 2}, {0, 2, 3}};
      for (const auto& tri : kTriangles) {
        float n[3] = {0, 0, 0};
        n[a] = static_cast<float>(s);
        for (float v : n) put_f(v);
        for (int k = 0; k < 3; ++k)
          for (int i = 0; i < 3; ++i) put_f(corner[tri[k]][i]);
        out.append(2, '\0');
      }
    }
  }
  return out;
}

ReplayData MakeSyntheticReplay(double duration_s, bool with_meshes) {
  constexpr double kPi = std::numbers::pi;
  ReplayData d;
  d.experiment = "replay_synthetic";
  d.condition = "balanced";
  // A name no page may choke on: it would end the data element, start a
  // comment or inject markup if embedded carelessly.
  d.context = "c1 </script><script>window.__injected=1</script><!-- \"quoted\" & ampersand";
  d.episode_id = 42;
  d.outcome = "goal";
  d.urdf_text = ReadFile(std::string(TRACER_SOURCE_DIR) + "/experiments/robots/go2.urdf");
  if (with_meshes) {
    const auto insert_after = [&](const std::string& anchor, const std::string& text) {
      const std::size_t p = d.urdf_text.find(anchor);
      if (p == std::string::npos) throw std::runtime_error("go2.urdf has no " + anchor);
      d.urdf_text.insert(p + anchor.size(), text);
    };
    insert_after("<link name=\"base\">",
                 "\n    <visual><origin xyz=\"0 0 0.01\" rpy=\"0 0 0\"/>"
                 "<geometry><mesh filename=\"package://tracer_test/meshes/trunk.stl\"/></geometry>"
                 "<material name=\"orange\"><color rgba=\"0.95 0.55 0.1 1\"/></material></visual>");
    insert_after("<link name=\"FL_hip\">",
                 "\n    <visual><geometry><mesh filename=\"package://tracer_test/meshes/not_embedded.dae\"/>"
                 "</geometry></visual>");
    d.mesh_files["package://tracer_test/meshes/trunk.stl"] = BoxStl(0.40, 0.11, 0.13);
  }
  const char* legs[] = {"FL", "FR", "RL", "RR"};
  for (const char* leg : legs)
    for (const char* j : {"hip", "thigh", "calf"}) d.joint_names.push_back(std::string(leg) + "_" + j + "_joint");

  // Terrain: 61 x 31 nodes, 5 cm apart, from (-0.75, -0.75); gentle bumps;
  // "grass" for x < 0.45 m, "ice" beyond.
  ReplayTerrain& t = d.terrain;
  t.nx = 61;
  t.ny = 31;
  t.spacing_m = 0.05;
  t.origin_x_m = -0.75;
  t.origin_y_m = -0.75;
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      const double x = t.origin_x_m + ix * t.spacing_m, y = t.origin_y_m + iy * t.spacing_m;
      t.heights_m.push_back(0.008 * std::sin(3.0 * x) * std::cos(4.0 * y));
      t.material_id.push_back(x < 0.45 ? 0 : 1);
    }
  }
  t.materials = {{"grass", 0.9, 2.0e4, "#7fb069"}, {"ice", 0.3, 1.0e5, "#bfe3f5"}};
  d.goal_xy_m = {1.5, 0.0};
  d.success_radius_m = 0.25;

  // Frames: trot with period 0.5 s; FL and RR swing together, FR and RL half
  // a period later. Hip origins and leg lengths as in go2.urdf.
  const double hip_x[] = {0.1934, 0.1934, -0.1934, -0.1934};
  const double hip_y[] = {0.0465 + 0.0955, -0.0465 - 0.0955, 0.0465 + 0.0955, -0.0465 - 0.0955};
  const double phase[] = {0.0, kPi, kPi, 0.0};
  const double l = 0.213, foot_r = 0.022, period = 0.5;
  ReplayFrames& f = d.frames;
  f.dt_s = 0.02;
  const int n = static_cast<int>(std::lround(duration_s / f.dt_s)) + 1;
  for (int i = 0; i < n; ++i) {
    const double ts = i * f.dt_s;
    const double base_z = 0.29 + 0.005 * std::sin(4 * kPi * ts / period);
    f.t_s.push_back(ts);
    f.base_p_W.push_back({0.5 * ts / 3.0, 0.0, base_z});
    const double yaw = 0.03 * std::sin(2 * kPi * ts / 3.0);
    f.base_q_WB.push_back({0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)});
    std::vector<double> q;
    std::array<ReplayFoot, 4> feet{};
    for (int k = 0; k < 4; ++k) {
      const double s = std::sin(2 * kPi * ts / period + phase[k]);
      const bool swing = s > 0;
      const double hip = 0.06 * s, thigh = 0.9 - 0.35 * s, calf = -1.8 + (swing ? -0.5 * s : 0.15 * s);
      q.insert(q.end(), {hip, thigh, calf});
      // Foot in the body frame (hip roll ignored), then in W (yaw only).
      const double bx = hip_x[k] - l * std::sin(thigh) - l * std::sin(thigh + calf);
      const double bz = -l * std::cos(thigh) - l * std::cos(thigh + calf);
      const double c = std::cos(yaw), sn = std::sin(yaw);
      ReplayFoot& foot = feet[k];
      foot.p_W = {f.base_p_W.back()[0] + c * bx - sn * hip_y[k], sn * bx + c * hip_y[k], base_z + bz};
      foot.contact = !swing;
      if (foot.contact) {
        foot.p_W[2] = foot_r;
        foot.f_W_N = {4.0 * std::cos(2 * kPi * ts / period), 0.5 * (k % 2 == 0 ? 1 : -1), 74.0 + 10.0 * -s};
      }
    }
    f.q_rad.push_back(q);
    f.feet.push_back(feet);
  }

  // Decisions every 0.2 s: Θ, the three costs and a response error (its
  // first value missing).
  ReplayDecisions& dec = d.decisions;
  const int m = static_cast<int>(std::floor(duration_s / 0.2 + 1e-9));
  ReplaySeries vx{"v_x_mps", "m/s", {}}, wz{"omega_z_radps", "rad/s", {}}, h{"body_height_m", "m", {}},
      cm{"c_m", "", {}}, cs{"c_s", "", {}}, ce{"c_e", "", {}}, re{"response_error", "m/s", {}};
  for (int k = 0; k < m; ++k) {
    const double ts = 0.2 * k;
    dec.t_s.push_back(ts);
    vx.values.push_back(0.15 + 0.05 * std::sin(ts));
    wz.values.push_back(0.02 * std::cos(2 * ts));
    h.values.push_back(0.29);
    cm.values.push_back(1.0 - 0.2 * ts);
    cs.values.push_back(0.1 + 0.02 * std::sin(3 * ts));
    ce.values.push_back(0.4 + 0.1 * ts);
    re.values.push_back(k == 0 ? std::nullopt : std::optional<double>(0.02 * std::sin(5 * ts)));
  }
  dec.series = {vx, wz, h, cm, cs, ce, re};
  return d;
}

}  // namespace tracer::analysis::testing
