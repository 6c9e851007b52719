#include "analysis/strategy/training_curves.h"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "analysis/common/figure_kit.h"
#include "analysis/common/palette.h"
#include "analysis/common/rows.h"
#include "analysis/sql_sources.h"
#include "analysis/common/svg.h"
#include "core/common/error.h"
#include "core/store/result_store.h"

namespace tracer::analysis {

using nlohmann::json;

TrainingCurve ReadTrainingCurve(ResultStore& store, const std::string& label) {
  const QueryRows runs = RunQuery(store, sql::k_training_runs_sql);
  if (runs.size() != 1)
    throw InputError(label + ": expected the database of one training run (tracer train --db), found " +
                     std::to_string(runs.size()) + " runs");
  TrainingCurve c;
  c.label = label;
  const QueryRows::Row run = runs[0];
  c.run_name = run.Text("name");
  for (const QueryRows::Row r : RunQuery(store, sql::k_training_curve_sql, {{":run", run.Int("training_run_id")}}))
    c.points.push_back({static_cast<int>(r.Int("iteration")), r.Double("mean_return"), r.Double("max_return"),
                        r.Double("min_return"), static_cast<int>(r.Int("episodes")), static_cast<int>(r.Int("goals")),
                        static_cast<int>(r.Int("falls")), static_cast<int>(r.Int("failures")),
                        r.Double("wall_time_s")});
  if (c.points.empty()) throw InputError(label + ": the training run '" + c.run_name + "' has no finished iteration");
  return c;
}

std::string RenderTrainingMarkdown(const std::vector<TrainingCurve>& curves) {
  std::string out = "# Training curves\n\n";
  out += "| run | training spec | iterations | wall time (s) | rollouts reaching the goal, first / last iteration | "
         "mean score, first / best / last |\n|---|---|---|---|---|---|\n";
  for (const TrainingCurve& c : curves) {
    double wall = 0.0, best = -INFINITY;
    for (const TrainingPoint& p : c.points) {
      wall += p.wall_time_s;
      best = std::max(best, p.mean_return);
    }
    const TrainingPoint &first = c.points.front(), &last = c.points.back();
    out += fmt::format("| {} | {} | {} | {:.0f} | {}/{} / {}/{} | {:.1f} / {:.1f} / {:.1f} |\n", c.label, c.run_name,
                       c.points.size(), wall, first.goals, first.episodes, last.goals, last.episodes,
                       first.mean_return, best, last.mean_return);
  }
  out += "\nPer iteration (rollouts reaching the goal / rollouts; mean score):\n\n| iteration |";
  for (const TrainingCurve& c : curves) out += " " + c.label + " |";
  out += "\n|---|";
  for (std::size_t i = 0; i < curves.size(); ++i) out += "---|";
  out += "\n";
  std::size_t longest = 0;
  for (const TrainingCurve& c : curves) longest = std::max(longest, c.points.size());
  for (std::size_t i = 0; i < longest; ++i) {
    out += fmt::format("| {} |", i);
    for (const TrainingCurve& c : curves)
      out += i < c.points.size() ? fmt::format(" {}/{}; {:.1f} |", c.points[i].goals, c.points[i].episodes,
                                               c.points[i].mean_return)
                                 : " |";
    out += "\n";
  }
  return out;
}

std::string RenderTrainingJson(const std::vector<TrainingCurve>& curves) {
  json out = json::array();
  for (const TrainingCurve& c : curves) {
    json points = json::array();
    for (const TrainingPoint& p : c.points)
      points.push_back({{"iteration", p.iteration},     {"mean_return", p.mean_return}, {"max_return", p.max_return},
                        {"min_return", p.min_return},   {"episodes", p.episodes},       {"goals", p.goals},
                        {"falls", p.falls},             {"failures", p.failures},       {"wall_time_s", p.wall_time_s}});
    out.push_back({{"label", c.label}, {"training_spec", c.run_name}, {"iterations", points}});
  }
  return out.dump(1);
}

std::string RenderTrainingSvg(const std::vector<TrainingCurve>& curves) {
  // Two panels side by side, one line per run in each: the mean episode
  // score, and the share of the iteration's rollouts that reached the goal.
  constexpr double kPanelW = 360, kPanelH = 230, kLeft = 64, kTop = 40, kGap = 80, kBottom = 80;
  const double width = kLeft + 2 * kPanelW + kGap + 20, height = kTop + kPanelH + kBottom;
  std::vector<std::string> labels;
  for (const TrainingCurve& c : curves) labels.push_back(c.label);
  const ConditionPalette palette(labels, {});
  svg::Writer w(width, height, "fig-training", "Training curves",
                "Mean episode score and share of rollouts reaching the goal per ARS iteration, one line per run");
  double max_it = 1, lo = INFINITY, hi = -INFINITY;
  for (const TrainingCurve& c : curves)
    for (const TrainingPoint& p : c.points) {
      max_it = std::max(max_it, static_cast<double>(p.iteration));
      lo = std::min(lo, p.mean_return);
      hi = std::max(hi, p.mean_return);
    }
  if (!(hi > lo)) hi = lo + 1;
  const auto [ylo, yhi] = svg::NiceRange(lo, hi);
  struct Panel {
    double x0;
    double y0, y1;
    std::string title, label;
    bool share;
  };
  const std::vector<Panel> panels = {
      {kLeft, ylo, yhi, "(a) mean episode score", "score", false},
      {kLeft + kPanelW + kGap, 0.0, 1.0, "(b) rollouts reaching the goal", "share of rollouts", true}};
  for (const Panel& p : panels) {
    const svg::LinearScale xs{0, max_it, p.x0, p.x0 + kPanelW};
    const svg::LinearScale ys{p.y0, p.y1, kTop + kPanelH, kTop};
    fig::Title(w, p.x0, kTop - 14, p.title);
    fig::Axis(w, true, ys, svg::NiceTicks(p.y0, p.y1), p.x0, p.x0 + kPanelW, p.label);
    fig::Axis(w, false, xs, svg::NiceTicks(0, max_it), kTop + kPanelH, kTop, "iteration");
    for (const TrainingCurve& c : curves) {
      std::string d;
      for (const TrainingPoint& pt : c.points) {
        const double v = p.share ? (pt.episodes > 0 ? static_cast<double>(pt.goals) / pt.episodes : 0.0)
                                 : pt.mean_return;
        d += fmt::format("{}{} {}", d.empty() ? "M" : " L", svg::Num(xs(pt.iteration), 1), svg::Num(ys(v), 1));
      }
      std::vector<svg::Attr> attrs = {{"d", d}, {"fill", "none"}, {"stroke", palette.Colour(c.label)},
                                      {"stroke-width", "1.6"}};
      if (const std::string dash = palette.Dash(c.label); !dash.empty()) attrs.push_back({"stroke-dasharray", dash});
      w.Element("path", attrs, c.label);
    }
  }
  fig::Legend(w, kLeft, height - 22, labels, palette, fig::Swatch::kLine);
  return w.Finish();
}

}  // namespace tracer::analysis
