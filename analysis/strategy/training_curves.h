#pragma once
// The training curves of one or more `tracer train` runs (one database per
// run, e.g. one per ARS seed): per iteration the mean, best and worst
// episode score, the rollouts that reached the goal, falls and failures,
// and the iteration's wall time — as a Markdown table, JSON, and an SVG
// figure with one line per run (score, and the share of rollouts reaching
// the goal).

#include <string>
#include <vector>

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

struct TrainingPoint {
  int iteration = 0;
  double mean_return = 0, max_return = 0, min_return = 0;
  int episodes = 0, goals = 0, falls = 0, failures = 0;
  double wall_time_s = 0;
};

struct TrainingCurve {
  std::string label;     ///< the run's name in the figure (its database file, by default)
  std::string run_name;  ///< the training spec's name
  std::vector<TrainingPoint> points;  ///< by iteration
};

/// The curve of the database's one training run. Throws InputError naming
/// `label` when it holds none, or several.
TrainingCurve ReadTrainingCurve(ResultStore& store, const std::string& label);

std::string RenderTrainingMarkdown(const std::vector<TrainingCurve>& curves);
std::string RenderTrainingJson(const std::vector<TrainingCurve>& curves);
std::string RenderTrainingSvg(const std::vector<TrainingCurve>& curves);

}  // namespace tracer::analysis
