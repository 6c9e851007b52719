#include "analysis/replay/replay_episode.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/common/rows.h"
#include "analysis/replay/replay_page.h"
#include "analysis/sql_sources.h"
#include "core/common/error.h"
#include "core/common/json_file.h"
#include "analysis/common/stored_run.h"
#include "core/common/sha256.h"
#include "core/experiment/runner.h"
#include "core/experiment/spec.h"
#include "core/layers/theta.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"
#include "core/sim/world.h"
#include "core/store/result_store.h"
#include "core/store/sql_value.h"
#include "core/trial/trial.h"

namespace tracer::analysis {

namespace {

constexpr double kFramePeriod_s = 0.02;  // 50 Hz
constexpr double kDecisionTolerance = 1e-9;

// Frames every kFramePeriod_s of simulated time, from the true state.
class FrameRecorder final : public StepObserver {
 public:
  explicit FrameRecorder(ReplayFrames& frames) : frames_(frames) { frames_.dt_s = kFramePeriod_s; }

  void OnPhysicsStep(const World& world) override {
    const double t = world.time_s();
    if (!frames_.t_s.empty() && t < next_t_ - 1e-9) return;
    next_t_ = t + kFramePeriod_s;
    const RobotState x = world.TrueState();
    frames_.t_s.push_back(t);
    frames_.base_p_W.push_back({x.p_W_base_m.x(), x.p_W_base_m.y(), x.p_W_base_m.z()});
    frames_.base_q_WB.push_back({x.q_WB.x(), x.q_WB.y(), x.q_WB.z(), x.q_WB.w()});
    frames_.q_rad.emplace_back(x.q_rad.data(), x.q_rad.data() + x.q_rad.size());
    std::array<ReplayFoot, 4> feet;
    for (int leg = 0; leg < 4; ++leg) {
      const FootSensing& f = world.Feet()[static_cast<std::size_t>(leg)];
      feet[static_cast<std::size_t>(leg)] = {
          {f.p_W_foot_m.x(), f.p_W_foot_m.y(), f.p_W_foot_m.z()}, f.contact, {f.f_W_N.x(), f.f_W_N.y(), f.f_W_N.z()}};
    }
    frames_.feet.push_back(feet);
  }

 private:
  ReplayFrames& frames_;
  double next_t_ = 0.0;
};

// The frames as the worker's payload: JSON arrays (5 significant digits are
// all the page keeps, but exact doubles cost nothing here).
std::string EncodeFrames(const ReplayFrames& f) {
  nlohmann::json feet = nlohmann::json::array();
  for (const auto& four : f.feet) {
    nlohmann::json row = nlohmann::json::array();
    for (const ReplayFoot& foot : four) row.push_back({foot.p_W, foot.contact, foot.f_W_N});
    feet.push_back(std::move(row));
  }
  return nlohmann::json{{"dt_s", f.dt_s}, {"t_s", f.t_s}, {"p", f.base_p_W}, {"q", f.base_q_WB},
                        {"joints", f.q_rad}, {"feet", feet}}
      .dump();
}

ReplayFrames DecodeFrames(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  ReplayFrames f;
  f.dt_s = j.at("dt_s").get<double>();
  f.t_s = j.at("t_s").get<std::vector<double>>();
  f.base_p_W = j.at("p").get<std::vector<std::array<double, 3>>>();
  f.base_q_WB = j.at("q").get<std::vector<std::array<double, 4>>>();
  f.q_rad = j.at("joints").get<std::vector<std::vector<double>>>();
  for (const auto& row : j.at("feet")) {
    std::array<ReplayFoot, 4> four;
    for (std::size_t leg = 0; leg < 4; ++leg)
      four[leg] = {row.at(leg).at(0).get<std::array<double, 3>>(), row.at(leg).at(1).get<bool>(),
                   row.at(leg).at(2).get<std::array<double, 3>>()};
    f.feet.push_back(four);
  }
  return f;
}

// Runs in the worker process: records the frames and sends them back as
// the trial's payload (TrialHooks::AfterEpisode), so that a replay gets the
// same crash isolation and watchdog as `tracer run`.
class RecordFrames final : public TrialHooks {
 public:
  StepObserver* Observer(int) override { return &recorder_; }
  std::string AfterEpisode(int, const EpisodeLayers&, const EpisodeRecord&) override { return EncodeFrames(frames_); }

 private:
  ReplayFrames frames_;
  FrameRecorder recorder_{frames_};
};

// The terrain as the page draws it: the map's grid (every k-th node when
// larger than kReplayMaxTerrainNodes), or for flat ground a 5 cm grid over
// the walk, so that patches show; each node coloured by its material.
ReplayTerrain TerrainOf(const TerrainContext& ctx, const Eigen::Vector2d& goal) {
  const TerrainMap map = TerrainMap::FromContext(ctx);
  ReplayTerrain t;
  std::vector<GroundMaterial> materials = {ctx.BaseGround()};
  for (const GroundStrip& s : ctx.GroundStrips())
    if (std::find(materials.begin(), materials.end(), s.material) == materials.end()) materials.push_back(s.material);
  for (std::size_t i = 0; i < materials.size(); ++i)
    t.materials.push_back({i == 0 ? "ground" : fmt::format("patch {}", i), materials[i].friction,
                           materials[i].contact_stiffness_Npm, ""});
  int stride = 1;
  if (map.is_flat()) {
    t.spacing_m = 0.05;
    t.origin_x_m = std::min(0.0, goal.x()) - 1.0;
    t.origin_y_m = std::min(0.0, goal.y()) - 1.0;
    t.nx = static_cast<int>(std::ceil((std::abs(goal.x()) + 2.0) / t.spacing_m)) + 1;
    t.ny = static_cast<int>(std::ceil((std::abs(goal.y()) + 2.0) / t.spacing_m)) + 1;
  } else {
    while (static_cast<std::int64_t>(map.nx() / stride) * (map.ny() / stride) > kReplayMaxTerrainNodes) ++stride;
    t.spacing_m = map.spacing_m() * stride;
    t.origin_x_m = map.origin_W_m().x();
    t.origin_y_m = map.origin_W_m().y();
    t.nx = (map.nx() - 1) / stride + 1;
    t.ny = (map.ny() - 1) / stride + 1;
  }
  for (int iy = 0; iy < t.ny; ++iy)
    for (int ix = 0; ix < t.nx; ++ix) {
      const double x = t.origin_x_m + ix * t.spacing_m, y = t.origin_y_m + iy * t.spacing_m;
      t.heights_m.push_back(map.is_flat() ? 0.0 : map.NodeHeight(ix * stride, iy * stride));
      const GroundMaterial g = ctx.GroundAt(x, y);
      t.material_id.push_back(
          static_cast<int>(std::find(materials.begin(), materials.end(), g) - materials.begin()));
    }
  return t;
}

struct StoredEpisode {
  std::string experiment, condition, context, outcome;
  StoredRun run;  ///< the experiment's spec, as the run read it
  int repeat = 0;
  std::int64_t seed = 0;
  std::string status, failure_reason; ///< as stored
};

StoredEpisode LoadStored(ResultStore& store, const std::string& db, std::int64_t episode_id) {
  const QueryRows q = RunQuery(store, sql::k_replay_episode_sql, {{":episode_id", episode_id}});
  if (q.size() == 0)
    throw InputError(fmt::format("{}: no episode {} (tracer db info lists the experiments)", db, episode_id));
  const QueryRows::Row r = q[0];
  StoredEpisode s;
  s.experiment = r.Text("experiment");
  s.condition = r.Text("condition");
  s.context = r.Text("context");
  s.outcome = r.Text("outcome");
  s.repeat = static_cast<int>(r.Int("repeat_index"));
  s.seed = r.Int("seed");
  s.status = r.Text("status");
  s.failure_reason = r.Text("failure_reason");
  s.run = LoadStoredRun(store, db, r.Int("experiment_id"));
  return s;
}

// What every replay of one experiment shares: its spec (loaded and checked
// once), the robot and its URDF text and meshes.
struct ReplaySource {
  ExperimentSpec spec;
  RobotModel robot;
  std::string urdf_text;
  std::map<std::string, std::string> mesh_files;
};

ReplaySource LoadSource(ResultStore& store, const std::string& db_label, const StoredEpisode& e,
                        const ReplayOptions& options, PluginRegistry& registry) {
  ExperimentSpec spec = LoadRunSpec(store, db_label, e.run, options.spec, registry);
  RobotModel robot = RobotModel::FromUrdfFile(spec.robot);
  std::string urdf = json_io::ReadText(spec.robot, "the robot file");
  // The meshes are the experiment's input files (core/model/robot_meshes.h):
  // only those, and only with the contents the run had.
  std::map<std::string, std::string> meshes;
  for (const InputFile& f : spec.input_files) {
    const std::string uri = MeshUriOf(f.pointer);
    if (uri.empty()) continue;
    std::string bytes = json_io::ReadText(f.path, "the mesh file");
    if (Sha256Hex(bytes) != f.sha256)
      throw InputError(fmt::format("{}: the mesh {} changed while the replay read it", db_label, f.path.string()));
    meshes[uri] = std::move(bytes);
  }
  return {std::move(spec), std::move(robot), std::move(urdf), std::move(meshes)};
}

EpisodeReplay ReplayWith(const ReplaySource& source, ResultStore& store, const std::string& db_label,
                         const StoredEpisode& e, std::int64_t episode_id, const ReplayOptions& options,
                         PluginRegistry& registry) {
  const ExperimentSpec& spec = source.spec;
  const RobotModel& robot = source.robot;
  const std::vector<Trial> trials = ExpandTrials(spec, {e.condition}, {e.context});
  const auto trial = std::find_if(trials.begin(), trials.end(), [&](const Trial& t) { return t.repeat == e.repeat; });
  if (trial == trials.end() || trial->seed != e.seed)
    throw InputError(fmt::format("{}: episode {} (repeat {}, seed {}) is not a trial of {}", db_label, episode_id,
                                 e.repeat, e.seed, spec.file));

  EpisodeReplay out;
  ReplayData& d = out.data;
  d.experiment = e.experiment;
  d.condition = e.condition;
  d.context = e.context;
  d.episode_id = episode_id;
  d.outcome = e.outcome;
  d.urdf_text = source.urdf_text;
  d.mesh_files = source.mesh_files;
  for (const JointData& j : robot.joints()) d.joint_names.push_back(j.name);
  const TerrainContext& ctx = spec.contexts[static_cast<std::size_t>(trial->context)].terrain;
  // The terrain this repeat walked on: its perturbation may redraw the seed.
  const TerrainContext walked = WalkedContext(ctx, DrawPerturbation(ctx.perturbation, trial->perturbation_seed));
  const Eigen::Vector2d goal =
      spec.task.goal_distance_m * Eigen::Vector2d(std::cos(spec.task.goal_bearing_rad), std::sin(spec.task.goal_bearing_rad));
  d.goal_xy_m = {goal.x(), goal.y()};
  d.success_radius_m = spec.task.success_radius_m;
  d.terrain = TerrainOf(walked, goal);

  // Run the trial again in a worker process, watching the physics: a layer
  // that crashes or hangs ends the worker, not the replay.
  const ConditionSpec& cond = spec.conditions[static_cast<std::size_t>(trial->condition)];
  const TrialSetting setting{&robot, spec.task, spec.timing, spec.metrics, spec.dir, options.episode_budget_s};
  const TrialInputs inputs{spec.LayersOf(cond), ctx, Preference(cond.preference), static_cast<std::uint64_t>(e.seed),
                           trial->perturbation_seed};
  RecordFrames hooks;
  TrialResult result;
  RunTrials(registry, setting, {inputs}, {0}, TrialRunOptions{}, &hooks,
            [&](int, TrialResult r) { result = std::move(r); });
  if (result.payload.empty())
    throw InputError(fmt::format("{}: episode {} ({} on {}) cannot be replayed: its re-simulation ended {}: {} "
                                 "(stored: {}{})",
                                 db_label, episode_id, e.condition, e.context, ToString(result.record.status),
                                 result.record.result.failure_reason, e.status,
                                 e.failure_reason.empty() ? std::string() : ": " + e.failure_reason));
  d.frames = DecodeFrames(result.payload);
  const EpisodeRecord& again = result.record;

  // The stored decisions: the page's series, and the check.
  // The series: every component of Θ, the three costs and the response error.
  std::vector<std::pair<std::string, std::string>> series;
  for (const ThetaComponent& c : kThetaComponents)
    series.emplace_back(std::string(c.name), c.unit == "1" ? std::string() : std::string(c.unit));
  for (const char* name : {"c_m", "c_s", "c_e", "response_error"}) series.emplace_back(name, "");
  const QueryRows rows = RunQuery(store, sql::k_replay_decisions_sql, {{":episode_id", episode_id}});
  for (const auto& [name, unit] : series) d.decisions.series.push_back({name, unit, {}});
  for (const QueryRows::Row r : rows) {
    d.decisions.t_s.push_back(r.Double("t_s"));
    for (std::size_t k = 0; k < series.size(); ++k) {
      const double v = r.Double(series[k].first);
      d.decisions.series[k].values.push_back(std::isfinite(v) ? std::optional<double>(v) : std::nullopt);
    }
  }
  // Leave out what the episode never set (a 3-D Strategy's gait, no predictor).
  std::erase_if(d.decisions.series, [](const ReplaySeries& s) {
    return std::none_of(s.values.begin(), s.values.end(), [](const auto& v) { return v.has_value(); });
  });

  ReplayCheck& c = out.check;
  if (again.decisions.size() != rows.size())
    throw InputError(fmt::format("{}: re-simulating episode {} gave {} decisions, the database holds {}: the replay "
                                 "would show another episode",
                                 db_label, episode_id, again.decisions.size(), rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const QueryRows::Row r = rows[i];
    const StrategyAction& th = again.decisions[i].theta;
    double dtheta = 0.0;  // over every component the decision carries
    for (const ThetaComponent& t : kThetaComponents)
      if (const std::optional<double> v = t.get(th)) dtheta = std::max(dtheta, std::abs(*v - r.Double(t.name)));
    const double dbase = std::hypot(again.decisions[i].base_x_m - r.Double("base_x_m"),
                                    again.decisions[i].base_y_m - r.Double("base_y_m"));
    c.max_theta_difference = std::max(c.max_theta_difference, dtheta);
    c.max_base_difference_m = std::max(c.max_base_difference_m, dbase);
    if (dtheta > kDecisionTolerance || dbase > kDecisionTolerance)
      throw InputError(fmt::format("{}: re-simulating episode {} differs from the database at decision {} (Θ by {:.3g}, "
                                   "base by {:.3g} m): the replay would show another episode",
                                   db_label, episode_id, i, dtheta, dbase));
    ++c.decisions;
  }
  return out;
}

}  // namespace

EpisodeReplay ReplayStoredEpisode(ResultStore& store, const std::string& db_label, std::int64_t episode_id,
                                  const ReplayOptions& options, PluginRegistry& registry) {
  const StoredEpisode e = LoadStored(store, db_label, episode_id);
  return ReplayWith(LoadSource(store, db_label, e, options, registry), store, db_label, e, episode_id, options,
                    registry);
}

std::vector<ReplayLink> WriteReportReplays(ResultStore& store, const std::string& db_label,
                                           std::int64_t experiment_id, const std::filesystem::path& out_dir,
                                           const ReplayOptions& options, PluginRegistry& registry,
                                           std::string* why_not) {
  std::vector<ReplayLink> links;
  std::optional<ReplaySource> source;
  for (const QueryRows::Row r : RunQuery(store, sql::k_replay_links_sql, {{":experiment_id", experiment_id}})) {
    ReplayLink l{r.Text("condition"), r.Text("context"), r.Text("outcome"), r.Int("episode_id"), {}, {}};
    l.page = std::filesystem::path("replay") / (l.condition + "_" + l.context) / "index.html";
    const StoredEpisode e = LoadStored(store, db_label, l.episode_id);
    if (!source) {
      try {
        source = LoadSource(store, db_label, e, options, registry);  // the experiment's, once
      } catch (const InputError& err) {
        if (why_not != nullptr) *why_not = err.what();
        return {};
      }
    }
    // An episode that crashed or hung in the run would do it again: say so
    // instead of waiting for the watchdog.
    if (e.status != "done") {
      l.missing = fmt::format("stored {}: {}; `tracer replay --episode {}` re-simulates it under the watchdog",
                              e.status, e.failure_reason, l.episode_id);
    } else {
      try {
        const EpisodeReplay replay = ReplayWith(*source, store, db_label, e, l.episode_id, options, registry);
        WriteReplayPage(replay.data, out_dir, l.page.parent_path());
      } catch (const InputError& err) {
        l.missing = err.what();
      }
    }
    links.push_back(l);
  }
  return links;
}

WrittenReport WriteFullReportWithReplays(ResultStore& store, const ExperimentSelector& selector,
                                         const std::filesystem::path& out_dir, const std::string& database_label,
                                         const ReplayOptions& options, PluginRegistry& registry) {
  const ExperimentSummary x = SelectExperiment(store, selector);
  const std::filesystem::path dir = out_dir.empty() ? DefaultReportDir(x.name) : out_dir;
  std::string why_not;
  const std::vector<ReplayLink> links =
      WriteReportReplays(store, database_label, x.id, dir, options, registry, &why_not);
  WrittenReport w = WriteFullReport(store, selector, dir, database_label, links, why_not);
  for (const ReplayLink& l : links)
    if (l.missing.empty()) w.files.push_back(dir / l.page);
  return w;
}

}  // namespace tracer::analysis
