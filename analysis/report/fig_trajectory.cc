// (d) One context's base paths over its terrain: the height map rebuilt from
// the stored context spec as grey shading with a colour bar, the goal and
// its success radius, the start, and one line per completed episode.

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/common/figure_kit.h"

namespace tracer::analysis::fig {

namespace {

using svg::Attrs;
using svg::LinearScale;
using svg::Num;
using svg::Writer;

// The world window drawn, and how it maps to pixels (equal scale on both axes).
struct View {
  double x0, x1, y0, y1;
  double scale;  ///< px per metre
  double left = 62, top = 62;
  double pw() const { return (x1 - x0) * scale; }
  double ph() const { return (y1 - y0) * scale; }
  LinearScale X() const { return {x0, x1, left, left + pw()}; }
  LinearScale Y() const { return {y0, y1, top + ph(), top}; }
};

// The paths, start and goal with a margin, at least 2 m each way.
View MakeView(const ReportData& d, const std::vector<Trajectory>& paths) {
  const Eigen::Vector2d& start = d.task.p_W_start_m;
  const Eigen::Vector2d& g = d.task.p_W_goal_m;
  View v{std::min(start(0), g(0)), std::max(start(0), g(0)), std::min(start(1), g(1)), std::max(start(1), g(1)), 0};
  for (const Trajectory& tr : paths)
    for (const auto& p : tr.p_W_base_m)
      if (Finite(p(0)) && Finite(p(1))) {
        v.x0 = std::min(v.x0, p(0));
        v.x1 = std::max(v.x1, p(0));
        v.y0 = std::min(v.y0, p(1));
        v.y1 = std::max(v.y1, p(1));
      }
  const double margin = 0.6 + d.task.success_radius_m;
  v.x0 -= margin, v.x1 += margin, v.y0 -= margin, v.y1 += margin;
  auto widen = [](double& lo, double& hi, double min_w) {
    if (hi - lo < min_w) {
      const double c = 0.5 * (lo + hi);
      lo = c - min_w / 2;
      hi = c + min_w / 2;
    }
  };
  widen(v.x0, v.x1, 2.0);
  widen(v.y0, v.y1, 2.0);
  v.scale = std::min(460.0 / (v.x1 - v.x0), 340.0 / (v.y1 - v.y0));
  return v;
}

std::string TrajectoryCaption(const ReportData& d, const std::string& ctx) {
  std::string describe;
  if (const auto s = d.context_specs.find(ctx); s != d.context_specs.end()) {
    const TerrainContext& c = s->second;
    describe = c.terrain.type == "flat" ? "flat ground" : fmt::format("{} seed {}", c.terrain.type, c.terrain.seed);
    describe += fmt::format(", μ = {}", Num(c.friction, 2));
    if (c.payload_kg > 0) describe += fmt::format(", payload {} kg", Num(c.payload_kg, 2));
  }
  return fmt::format(
      "Context {} ({}). Lines: the base position (world frame, metres) at the end of every decision of each "
      "completed episode, from the start (white circle) to the last decision (filled marker); the dashed circle is "
      "the goal's success radius. Shading: ground height of the context's terrain, rebuilt from its stored "
      "spec, darker is lower; white is outside the terrain grid.",
      ctx, describe.empty() ? "terrain not stored" : describe);
}

// Heights sampled on at most 80 cells along the longer side and no finer than
// the map's own grid (NaN outside the map), with their range.
struct HeightGrid {
  int nx = 1, ny = 1;
  double cx = 0, cy = 0;
  std::vector<double> h;
  double lo = 0, hi = 0;
};
HeightGrid SampleHeights(const TerrainMap& map, const View& v) {
  const double ex = v.x1 - v.x0, ey = v.y1 - v.y0;
  const double cell = std::max(map.spacing_m(), std::max(ex, ey) / 80.0);
  HeightGrid g;
  g.nx = std::max(1, static_cast<int>(std::ceil(ex / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil(ey / cell)));
  g.cx = ex / g.nx, g.cy = ey / g.ny;
  g.h.assign(static_cast<std::size_t>(g.nx) * g.ny, NAN);
  g.lo = std::numeric_limits<double>::infinity();
  g.hi = -g.lo;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double px = v.x0 + (i + 0.5) * g.cx, py = v.y0 + (j + 0.5) * g.cy;
      if (!map.Contains(px, py)) continue;
      const double z = map.HeightAt(px, py);
      g.h[static_cast<std::size_t>(j) * g.nx + i] = z;
      g.lo = std::min(g.lo, z);
      g.hi = std::max(g.hi, z);
    }
  if (!(g.hi >= g.lo)) g.lo = g.hi = 0;
  return g;
}

constexpr int kLevels = 24;
int Level(const HeightGrid& g, double v) {
  if (!Finite(v)) return -1;
  if (g.hi == g.lo) return kLevels / 2;
  return std::clamp(static_cast<int>((v - g.lo) / (g.hi - g.lo) * kLevels), 0, kLevels - 1);
}
std::string Grey(int l) {
  const double g = 0.60 + 0.37 * (l + 0.5) / kLevels;
  return svg::Rgb(g, g, g);
}

// The shading: equal greys merged along each row.
void DrawHeights(Writer& w, const HeightGrid& g, const View& v) {
  const LinearScale x = v.X(), y = v.Y();
  for (int j = 0; j < g.ny; ++j) {
    int i = 0;
    while (i < g.nx) {
      const int l = Level(g, g.h[static_cast<std::size_t>(j) * g.nx + i]);
      int k = i + 1;
      while (k < g.nx && Level(g, g.h[static_cast<std::size_t>(j) * g.nx + k]) == l) ++k;
      const double rx = x(v.x0 + i * g.cx), ry = y(v.y0 + (j + 1) * g.cy);
      w.Element("rect", {{"x", rx, 1}, {"y", ry, 1}, {"width", (k - i) * g.cx * v.scale + 0.4, 1},
                         {"height", g.cy * v.scale + 0.4, 1}, {"fill", l < 0 ? "#ffffff" : Grey(l)}});
      i = k;
    }
  }
}

void DrawColourBar(Writer& w, const HeightGrid& g, const View& v) {
  const double bx = v.left + v.pw() + 22, by0 = v.top + 14, bh = std::min(v.ph() - 28, 200.0);
  const LinearScale hy{g.lo, g.hi, by0 + bh, by0};
  for (int l = 0; l < kLevels; ++l)
    w.Element("rect", {{"x", bx}, {"y", by0 + bh * (kLevels - 1 - l) / kLevels}, {"width", 14},
                       {"height", bh / kLevels + 0.4}, {"fill", Grey(l)}});
  w.Element("rect", {{"x", bx}, {"y", by0}, {"width", 14}, {"height", bh}, {"fill", "none"}, {"stroke", kInk},
                     {"stroke-width", 0.6}, {"class", "colourbar"}});
  const std::vector<double> ticks = svg::NiceTicks(100 * g.lo, 100 * g.hi, 4);
  const int dec = TickDecimals(ticks);
  for (double tcm : ticks) {
    const double py = hy(tcm / 100);
    if (py < by0 - 0.5 || py > by0 + bh + 0.5) continue;
    w.Element("line", {{"x1", bx + 14}, {"x2", bx + 18}, {"y1", py}, {"y2", py}, {"stroke", kInk}});
    w.Text(bx + 20, py + 4, Num(tcm, dec), {{"font-size", "10"}});
  }
  w.Text(bx - 2, by0 - 6, "height [cm]", {{"font-size", "11"}});
}

void DrawTerrain(Writer& w, const ReportData& d, const std::string& ctx, const View& v) {
  const auto map_it = d.terrains.find(ctx);
  const TerrainMap* map = map_it == d.terrains.end() ? nullptr : &map_it->second;
  w.Open("g", {{"class", "terrain"}, {"shape-rendering", "crispEdges"}});
  if (map && !map->is_flat()) {
    const HeightGrid g = SampleHeights(*map, v);
    DrawHeights(w, g, v);
    DrawColourBar(w, g, v);
  } else {
    w.Element("rect", {{"x", v.left}, {"y", v.top}, {"width", v.pw()}, {"height", v.ph()}, {"fill", "#f0f0f0"}});
    w.Text(v.left + 8, v.top + 16,
           map ? "flat ground" : "terrain not rebuilt: " + (d.terrain_notes.count(ctx) ? d.terrain_notes.at(ctx) : ""),
           {{"font-size", "11"}, {"fill", kMuted}, {"class", "note"}});
  }
  w.Close();
}

void DrawGoal(Writer& w, const ReportData& d, const View& v) {
  const LinearScale x = v.X(), y = v.Y();
  const Eigen::Vector2d& g = d.task.p_W_goal_m;
  const double r = d.task.success_radius_m;
  w.Element("circle", {{"cx", x(g(0))}, {"cy", y(g(1))}, {"r", r * v.scale}, {"fill", "none"}, {"stroke", kInk},
                       {"stroke-dasharray", "4 3"}, {"class", "goal"}},
            fmt::format("goal ({:.2f}, {:.2f}) m, success radius {:.2f} m", g(0), g(1), r));
  w.Element("path", {{"d", fmt::format("M{} {}h10M{} {}v10", Num(x(g(0)) - 5), Num(y(g(1))), Num(x(g(0))),
                                       Num(y(g(1)) - 5))},
                     {"stroke", kInk}, {"stroke-width", 1.5}});
  w.Text(x(g(0)) + 6, y(g(1)) - r * v.scale - 4, "goal", {{"font-size", "11"}});
}

void DrawPaths(Writer& w, const ReportData& d, const std::vector<Trajectory>& paths, const View& v) {
  const LinearScale x = v.X(), y = v.Y();
  const Eigen::Vector2d& start = d.task.p_W_start_m;
  w.Open("g", {{"class", "paths"}, {"fill", "none"}, {"stroke-linejoin", "round"}, {"stroke-linecap", "round"}});
  for (const std::string& k : d.conditions)
    for (const Trajectory& tr : paths) {
      if (tr.condition != k) continue;
      std::string pts = Num(x(start(0)), 1) + "," + Num(y(start(1)), 1);
      int n = 1;
      for (const auto& p : tr.p_W_base_m) {
        if (!Finite(p(0)) || !Finite(p(1))) continue;
        pts += " " + Num(x(p(0)), 1) + "," + Num(y(p(1)), 1);
        ++n;
      }
      Attrs a = {{"points", pts},
                 {"stroke", d.palette.Colour(k)},
                 {"stroke-width", 2.2},
                 {"class", "path"},
                 {"data-condition", k},
                 {"data-repeat", std::to_string(tr.repeat_index)},
                 {"data-points", std::to_string(n)}};
      if (!d.palette.Dash(k).empty()) a.push_back({"stroke-dasharray", d.palette.Dash(k)});
      const Eigen::Vector2d last = tr.p_W_base_m.empty() ? start : tr.p_W_base_m.back();
      w.Element("polyline", a,
                fmt::format("{} repeat {}: {} decisions, outcome {}, last position ({:.2f}, {:.2f}) m", k,
                            tr.repeat_index, tr.p_W_base_m.size(), tr.outcome, last(0), last(1)));
    }
  w.Close();
}

void DrawEnds(Writer& w, const ReportData& d, const std::vector<Trajectory>& paths, const View& v) {
  const LinearScale x = v.X(), y = v.Y();
  w.Open("g", {{"class", "ends"}});
  for (const std::string& k : d.conditions)
    for (const Trajectory& tr : paths) {
      if (tr.condition != k || tr.p_W_base_m.empty()) continue;
      const Eigen::Vector2d& e = tr.p_W_base_m.back();
      if (!Finite(e(0)) || !Finite(e(1))) continue;
      w.Element("path", {{"d", MarkerPath(d.palette.Shape(k), x(e(0)), y(e(1)), 4.5)},
                         {"fill", d.palette.Colour(k)}, {"stroke", "#ffffff"}, {"stroke-width", 0.8},
                         {"class", "end"}},
                fmt::format("{} repeat {}: end, outcome {}", k, tr.repeat_index, tr.outcome));
    }
  w.Close();
}

}  // namespace

Figure TrajectoryFigure(const ReportData& d, const std::string& ctx) {
  Figure f;
  f.id = "fig-trajectory-" + svg::SafeId(ctx);
  f.file = "fig_trajectory_" + svg::SafeId(ctx) + ".svg";
  const auto traj_it = d.trajectories.find(ctx);
  static const std::vector<Trajectory> kNone;
  const std::vector<Trajectory>& paths = traj_it == d.trajectories.end() ? kNone : traj_it->second;
  f.title = fmt::format("Context {}: base paths over the terrain", ctx);
  f.caption = TrajectoryCaption(d, ctx);
  const View v = MakeView(d, paths);
  const double cbar_w = 96;
  Writer w(std::max(v.left + v.pw() + cbar_w, 560.0), v.top + v.ph() + 56, f.id, f.title, f.caption);
  Title(w, 12, 22, f.title);
  std::vector<std::string> present;
  for (const std::string& k : d.conditions)
    if (std::any_of(paths.begin(), paths.end(), [&](const Trajectory& tr) { return tr.condition == k; }))
      present.push_back(k);
  Legend(w, v.left, 46, present, d.palette, Swatch::kLine);
  DrawTerrain(w, d, ctx, v);
  const LinearScale x = v.X(), y = v.Y();
  Axis(w, true, y, svg::NiceTicks(v.y0, v.y1, 5), v.left, v.left + v.pw(), "y [m]");
  Axis(w, false, x, svg::NiceTicks(v.x0, v.x1, 6), v.top + v.ph(), v.top, "x [m]");
  w.Element("rect", {{"x", v.left}, {"y", v.top}, {"width", v.pw()}, {"height", v.ph()}, {"fill", "none"},
                     {"stroke", kInk}, {"stroke-width", 0.8}});
  DrawGoal(w, d, v);
  DrawPaths(w, d, paths, v);
  const Eigen::Vector2d& start = d.task.p_W_start_m;
  w.Element("circle", {{"cx", x(start(0))}, {"cy", y(start(1))}, {"r", 5}, {"fill", "#ffffff"}, {"stroke", kInk},
                       {"stroke-width", 1.5}, {"class", "start"}},
            "start");
  DrawEnds(w, d, paths, v);
  if (paths.empty())
    w.Text(v.left + 8, v.top + v.ph() - 10, "no completed episode in this context",
           {{"class", "note"}, {"fill", "#a00000"}});
  f.svg = w.Finish();
  return f;
}

}  // namespace tracer::analysis::fig
