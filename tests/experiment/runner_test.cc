#include "core/experiment/runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "core/common/error.h"
#include "core/model/perturbation.h"
#include "core/trial/episode.h"
#include "core/trial/trial.h"
#include "core/trial/metrics.h"
#include "core/records/record_codec.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"
#include "tests/support/db_rows.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

const fs::path kSpec = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/valid_minimal.json";

// ---- the paper's cost formulas against closed forms -------------------------

TEST(MetricsTest, TractionCostIsZeroInDeadBandAndOneAtUnsafeSlip) {
  MetricConstants k;
  EXPECT_DOUBLE_EQ(TractionCost(0.0, k), 0.0);
  EXPECT_DOUBLE_EQ(TractionCost(0.002, k), 0.0);
  EXPECT_DOUBLE_EQ(TractionCost(0.150, k), 1.0);
  EXPECT_NEAR(TractionCost(0.076, k), 0.25, 1e-15);  // halfway between v_db and v_unsafe
  EXPECT_DOUBLE_EQ(TractionCost(0.298, k), 4.0);     // not clipped above 1
}

TEST(MetricsTest, MotionCostClipsProgressAtVmax) {
  MetricConstants k;
  EXPECT_DOUBLE_EQ(MotionCost(0.0, k), 0.5);
  EXPECT_DOUBLE_EQ(MotionCost(0.40, k), 0.0);
  EXPECT_DOUBLE_EQ(MotionCost(0.80, k), 0.0);
  EXPECT_DOUBLE_EQ(MotionCost(-0.40, k), 1.0);
  EXPECT_DOUBLE_EQ(MotionCost(0.20, k), 0.25);
}

TEST(MetricsTest, PostureCostIsTheLargerSquaredRatio) {
  MetricConstants k;
  EXPECT_DOUBLE_EQ(PostureCost(0.0, 0.0, k), 0.0);
  EXPECT_NEAR(PostureCost(-0.175, 0.0875, k), 0.25, 1e-15);
  EXPECT_NEAR(PostureCost(0.0875, 0.35, k), 1.0, 1e-15);
}

TEST(MetricsTest, DecisionCostsAndRewardFollowThePaper) {
  MetricConstants k;
  DecisionMeter m(k);
  // 100 steps, 0.2 J each = 20 J; foot 0 established with slip 0.076 half the time.
  for (int i = 0; i < 100; ++i) m.AddStep(0.2, {i % 2 ? 0.076 : 0.0, 0, 0, 0}, {true, false, false, false}, i < 10);
  const Conditioning beta({0.7, 0.15, 0.15});
  const DecisionCosts c = m.Finish(/*d_prev*/ 2.0, /*d_now*/ 1.96, 0.2, 0.2, 0.0875, 0.0, 0.0, beta);
  EXPECT_NEAR(c.c_motion, 0.5 * (1.0 - 0.2 / 0.4), 1e-12);     // v_prog 0.2 m/s
  EXPECT_NEAR(c.c_traction, 0.125, 1e-12);                     // mean of 0 and 0.25
  EXPECT_NEAR(c.c_posture, 0.0625, 1e-12);
  EXPECT_NEAR(c.c_stability, 0.125, 1e-12);
  EXPECT_NEAR(c.c_energy, 20.0 / (100.0 * 0.2 * 1.0), 1e-12);
  EXPECT_NEAR(c.c_aux, 0.5 * 0.1, 1e-12);                      // 10 % of steps clipped
  EXPECT_NEAR(c.reward, -(0.7 * c.c_motion + 0.15 * c.c_stability + 0.15 * c.c_energy) - c.c_aux, 1e-15);
}

TEST(MetricsTest, RmsMatchesHandComputedValue) {
  EXPECT_DOUBLE_EQ(Rms({3.0, -4.0}), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(Rms({}), 0.0);
}

// ---- seeds, codec ---------------------------------------------------------------

TEST(EpisodeSeedTest, DependsOnlyOnItsInputs) {
  EXPECT_EQ(EpisodeSeed(7, "balanced", "c1", 0), EpisodeSeed(7, "balanced", "c1", 0));
  EXPECT_NE(EpisodeSeed(7, "balanced", "c1", 0), EpisodeSeed(7, "balanced", "c1", 1));
  EXPECT_NE(EpisodeSeed(7, "balanced", "c1", 0), EpisodeSeed(7, "balanced", "c2", 0));
  EXPECT_NE(EpisodeSeed(7, "balanced", "c1", 0), EpisodeSeed(7, "motion", "c1", 0));
  EXPECT_NE(EpisodeSeed(7, "balanced", "c1", 0), EpisodeSeed(8, "balanced", "c1", 0));
  EXPECT_GE(EpisodeSeed(7, "balanced", "c1", 0), 0);
}

TEST(RecordCodecTest, RoundTripIsBitExact) {
  EpisodeRecord r;
  r.seed = 123456789012345;
  r.repeat_index = 2;
  r.status = EpisodeStatus::kFailed;
  r.result.outcome = EpisodeOutcome::kFall;
  r.result.energy_J = 1.0 / 3.0;
  r.result.failure_reason = "strategy layer: boom";
  DecisionRecord d;
  d.step = 4;
  d.t_s = 0.8;
  d.beta = {0.7, 0.15, 0.15};
  d.theta.v_x_mps = 0.1 + 0.2;
  d.theta.duty_factor = 0.65;
  d.costs.reward = -std::acos(-1.0);
  d.costs.c_traction = NAN;
  r.decisions.push_back(d);
  r.solves.push_back(SolveRecord{0.02, 1, false, true, 7, 1.25, 3.5, 1e-7});
  r.metrics.push_back({"x", 2.5, "m"});
  const EpisodeRecord back = DecodeEpisode(EncodeEpisode(r));
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.status, EpisodeStatus::kFailed);
  EXPECT_EQ(back.result.outcome, EpisodeOutcome::kFall);
  EXPECT_EQ(back.result.energy_J, r.result.energy_J);
  EXPECT_EQ(back.result.failure_reason, r.result.failure_reason);
  ASSERT_EQ(back.decisions.size(), 1u);
  EXPECT_EQ(back.decisions[0].theta.v_x_mps, d.theta.v_x_mps);
  EXPECT_EQ(back.decisions[0].theta.duty_factor, 0.65);
  EXPECT_FALSE(back.decisions[0].theta.swing_height_m.has_value());
  EXPECT_EQ(back.decisions[0].costs.reward, d.costs.reward);
  EXPECT_TRUE(std::isnan(back.decisions[0].costs.c_traction));
  EXPECT_EQ(back.solves[0].iterations, 7);
  EXPECT_TRUE(back.solves[0].used_fallback);
  EXPECT_EQ(back.metrics[0].unit, "m");
}

// ---- sweeps --------------------------------------------------------------------

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_runner_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunSummary Run(const fs::path& db, int jobs, bool resume = false, std::vector<std::string> contexts = {},
                 const std::vector<std::string>& sets = {}) {
    PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
    const ExperimentSpec spec = LoadSpec(kSpec, sets, registry);
    RunOptions o;
    o.db = db;
    o.jobs = jobs;
    o.resume = resume;
    o.contexts = std::move(contexts);
    return RunSweep(spec, registry, o);
  }

  static std::string Dump(const fs::path& db, const std::string& sql) { return testing::DumpRows(db, sql); }
  static constexpr const char* kEpisodeRows = testing::kEpisodeRowsSql;
  static constexpr const char* kDecisionRows = testing::kDecisionRowsSql;

  fs::path dir_;
};

TEST_F(RunnerTest, ExpandsConditionsTimesContextsInSpecOrder) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const ExperimentSpec spec = LoadSpec(kSpec, {"repeats=2"}, registry);
  const auto all = ExpandTrials(spec, {}, {});
  ASSERT_EQ(all.size(), 8u);
  EXPECT_EQ(all[3].condition, 0);
  EXPECT_EQ(all[3].context, 1);
  EXPECT_EQ(all[3].repeat, 1);
  const auto some = ExpandTrials(spec, {"motion"}, {"c2"});
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[0].index, 6);  // indices keep the full sweep's numbering
  EXPECT_THROW(ExpandTrials(spec, {"nope"}, {}), InputError);
}

TEST_F(RunnerTest, SameSpecGivesIdenticalRowsWhateverTheWorkerCount) {
  Run(dir_ / "a.sqlite", 0);
  Run(dir_ / "b.sqlite", 2);
  const std::string a = Dump(dir_ / "a.sqlite", kDecisionRows);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, Dump(dir_ / "b.sqlite", kDecisionRows));
  EXPECT_EQ(Dump(dir_ / "a.sqlite", kEpisodeRows), Dump(dir_ / "b.sqlite", kEpisodeRows));
}

TEST_F(RunnerTest, RecordsEveryDecisionAndEpisode) {
  const RunSummary s = Run(dir_ / "r.sqlite", 1);
  EXPECT_EQ(s.ran, 4);
  EXPECT_EQ(s.failed, 0);
  auto store = ResultStore::Open(dir_ / "r.sqlite", ResultStore::Access::kReadOnly);
  // 1 s timeout at 0.2 s decisions: 5 decisions per episode.
  const auto n = store->Query("SELECT count(*), min(step), max(step) FROM v_decision").rows[0];
  EXPECT_EQ(std::get<std::int64_t>(n[0]), 20);
  EXPECT_EQ(std::get<std::int64_t>(n[2]), 4);
  const auto ep = store->Query("SELECT DISTINCT outcome, n_decisions FROM v_episode").rows;
  ASSERT_EQ(ep.size(), 1u);
  EXPECT_EQ(std::get<std::string>(ep[0][0]), "timeout");
  // Provenance: plugins with hashes, params from the visitors.
  EXPECT_EQ(std::get<std::int64_t>(store->Query("SELECT count(*) FROM plugin").rows[0][0]), 4);
  EXPECT_EQ(std::get<std::string>(
                store->Query("SELECT value_json FROM param WHERE scope = 'condition/balanced/strategy' AND "
                             "name = 'v_x_mps'").rows[0][0]),
            "0.2");
}

// A condition may name its own Execution: it runs that one, the others the
// experiment's; the condition row says which, and its parameters are listed
// under the condition. Weaker joint gains change only that condition's
// episodes.
TEST_F(RunnerTest, AConditionRunsItsOwnExecutionAndOnlyItsEpisodesChange) {
  Run(dir_ / "shared.sqlite", 1);
  Run(dir_ / "own.sqlite", 1, false, {},
      {R"(conditions.1.execution={"plugin": "joint_pd", "params": {"kp_Nmprad": 10, "kd_Nmsprad": 0.5}})"});
  const char* per_condition =
      "SELECT condition, context, energy_J, roll_rms_rad, pitch_rms_rad FROM v_episode WHERE condition = '{}' "
      "ORDER BY episode_id";
  for (const char* condition : {"balanced", "motion"}) {
    const std::string shared = Dump(dir_ / "shared.sqlite", fmt::format(fmt::runtime(per_condition), condition));
    const std::string own = Dump(dir_ / "own.sqlite", fmt::format(fmt::runtime(per_condition), condition));
    ASSERT_FALSE(shared.empty());
    if (std::string(condition) == "balanced") EXPECT_EQ(own, shared) << "the other condition's episodes moved";
    else EXPECT_NE(own, shared) << "the condition's own Execution was not run";
  }
  auto store = ResultStore::Open(dir_ / "own.sqlite", ResultStore::Access::kReadOnly);
  EXPECT_EQ(Dump(dir_ / "own.sqlite", "SELECT name, execution_plugin FROM condition ORDER BY condition_id"),
            Dump(dir_ / "shared.sqlite", "SELECT name, execution_plugin FROM condition ORDER BY condition_id"));
  EXPECT_EQ(std::get<std::string>(store->Query("SELECT value_json FROM param WHERE scope = "
                                               "'condition/motion/execution' AND name = 'kp_Nmprad'").rows[0][0]),
            "10");
  EXPECT_EQ(std::get<std::int64_t>(
                store->Query("SELECT count(*) FROM param WHERE scope = 'condition/balanced/execution'").rows[0][0]),
            0);
  EXPECT_EQ(std::get<std::string>(
                store->Query("SELECT execution_plugin FROM condition WHERE name = 'motion'").rows[0][0]),
            "joint_pd");
}

TEST_F(RunnerTest, ResumeRunsOnlyWhatIsMissingAndEndsEqualToAFullRun) {
  Run(dir_ / "full.sqlite", 1);
  const RunSummary part = Run(dir_ / "part.sqlite", 1, false, {"c1"});
  EXPECT_EQ(part.ran, 2);
  EXPECT_THROW(Run(dir_ / "part.sqlite", 1), InputError);  // stored episodes and no --resume
  const RunSummary rest = Run(dir_ / "part.sqlite", 1, true);
  EXPECT_EQ(rest.skipped, 2);
  EXPECT_EQ(rest.ran, 2);
  EXPECT_EQ(Dump(dir_ / "part.sqlite", kDecisionRows), Dump(dir_ / "full.sqlite", kDecisionRows));
}

// ---- perturbed repeats -----------------------------------------------------

const std::vector<std::string> kPerturbed = {
    "repeats=3",
    "context_defaults.perturbation.start_xy_m=0.05",
    "context_defaults.perturbation.start_yaw_rad=0.1",
    "context_defaults.perturbation.redraw_terrain=true",
    "context_defaults.perturbation.state_noise.position_m=0.002",
    "context_defaults.perturbation.state_noise.joint_velocity_radps=0.05"};

TEST(RunEstimateTest, EpisodesSpreadOverWorkersAtThePlanningRate) {
  ExperimentSpec spec;
  spec.task.goal_distance_m = 3.0;  // 12 s at 0.25 m/s
  spec.task.timeout_s = 20.0;
  const RunEstimate e = EstimateRun(spec, 400, 2);
  EXPECT_EQ(e.workers, 2);
  EXPECT_DOUBLE_EQ(e.typical_s, 200 * 12.0 / kPlanningRealTimeFactor);
  EXPECT_DOUBLE_EQ(e.upper_bound_s, 200 * 20.0 / kPlanningRealTimeFactor);
  // Whole episodes per worker; -j 0 runs in one process.
  EXPECT_DOUBLE_EQ(EstimateRun(spec, 5, 2).upper_bound_s, 3 * 20.0 / kPlanningRealTimeFactor);
  EXPECT_EQ(EstimateRun(spec, 5, 0).workers, 1);
  // A goal farther than the timeout allows: the walk is the timeout.
  spec.task.goal_distance_m = 10.0;
  EXPECT_DOUBLE_EQ(EstimateRun(spec, 1, 1).typical_s, 20.0 / kPlanningRealTimeFactor);
  RunEstimate f;
  f.episodes = 135;
  f.workers = 2;
  f.typical_s = 3725.4;
  f.upper_bound_s = 59.6;
  EXPECT_EQ(FormatRunEstimate(f),
            "135 episodes on 2 workers: about 1:02:05 (at most 0:01:00 if every episode runs to its timeout)");
}

TEST(PerturbationTest, ASeedGivesItsOwnDrawWithinTheSpreadAndZeroSpreadGivesTheNominal) {
  Perturbation p;
  p.start_xy_m = 0.05;
  p.start_yaw_rad = 0.1;
  const PerturbationDraw a = DrawPerturbation(p, 17), b = DrawPerturbation(p, 18);
  EXPECT_NE(a.start_xy_m, b.start_xy_m);
  EXPECT_LE(a.start_xy_m.cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LE(std::abs(a.start_yaw_rad), 0.1);
  EXPECT_EQ(DrawPerturbation(p, 17).start_xy_m, a.start_xy_m);  // a function of the seed
  // Enabling the terrain redraw leaves the start pose's draw as it was.
  Perturbation q = p;
  q.redraw_terrain = true;
  EXPECT_EQ(DrawPerturbation(q, 17).start_xy_m, a.start_xy_m);
  EXPECT_EQ(DrawPerturbation(q, 17).start_yaw_rad, a.start_yaw_rad);
  const PerturbationDraw none = DrawPerturbation(Perturbation{}, 17);
  EXPECT_EQ(none.start_xy_m, Eigen::Vector2d::Zero());
  EXPECT_EQ(none.start_yaw_rad, 0.0);
  EXPECT_FALSE(none.redraw_terrain);
  EXPECT_FALSE(none.state_noise.Any());
  // The seed is the experiment's, the context's and the repeat's only.
  EXPECT_EQ(PerturbationSeed(7, "c1", 2), PerturbationSeed(7, "c1", 2));
  EXPECT_NE(PerturbationSeed(7, "c1", 2), PerturbationSeed(7, "c1", 1));
  EXPECT_NE(PerturbationSeed(7, "c1", 2), PerturbationSeed(7, "c2", 2));
  EXPECT_NE(PerturbationSeed(7, "c1", 2), PerturbationSeed(8, "c1", 2));
}

TEST_F(RunnerTest, PerturbedRepeatsDifferArePairedAcrossConditionsAndReproduce) {
  Run(dir_ / "a.sqlite", 2, false, {}, kPerturbed);
  Run(dir_ / "b.sqlite", 0, false, {}, kPerturbed);
  EXPECT_EQ(Dump(dir_ / "a.sqlite", kDecisionRows), Dump(dir_ / "b.sqlite", kDecisionRows));
  EXPECT_EQ(Dump(dir_ / "a.sqlite", kEpisodeRows), Dump(dir_ / "b.sqlite", kEpisodeRows));

  auto store = ResultStore::Open(dir_ / "a.sqlite", ResultStore::Access::kReadOnly);
  // Every condition of one (context, repeat) has the same perturbation seed,
  // the one derived from (experiment seed 7, context, repeat).
  const auto seeds = store->Query(
      "SELECT context, repeat_index, count(DISTINCT perturbation_seed), min(perturbation_seed), count(*) "
      "FROM v_episode GROUP BY context, repeat_index ORDER BY context, repeat_index").rows;
  ASSERT_EQ(seeds.size(), 6u);
  for (const auto& row : seeds) {
    EXPECT_EQ(std::get<std::int64_t>(row[2]), 1);
    EXPECT_EQ(std::get<std::int64_t>(row[4]), 2);  // both conditions
    EXPECT_EQ(std::get<std::int64_t>(row[3]),
              PerturbationSeed(7, std::get<std::string>(row[0]), static_cast<int>(std::get<std::int64_t>(row[1]))));
  }
  // The repeats of one cell differ from each other (start pose, terrain,
  // noise): three distinct trajectories per (condition, context).
  const auto distinct = store->Query(
      "SELECT condition, context, count(DISTINCT base_x_m || ',' || base_y_m || ',' || base_yaw_rad) "
      "FROM v_decision WHERE step = 0 GROUP BY condition, context").rows;
  ASSERT_EQ(distinct.size(), 4u);
  for (const auto& row : distinct) EXPECT_EQ(std::get<std::int64_t>(row[2]), 3) << std::get<std::string>(row[0]);

  // The start pose is the draw's: the trunk begins where the draw puts it
  // and the first decision's pose is near it (a standing robot drifts
  // millimetres in 0.2 s).
  const auto first = store->Query(
      "SELECT e.context, e.repeat_index, d.base_x_m, d.base_y_m, d.base_yaw_rad FROM v_decision d "
      "JOIN v_episode e USING (episode_id) WHERE d.step = 0 AND e.condition = 'balanced'").rows;
  Perturbation p;
  p.start_xy_m = 0.05;
  p.start_yaw_rad = 0.1;
  for (const auto& row : first) {
    const PerturbationDraw draw = DrawPerturbation(
        p, PerturbationSeed(7, std::get<std::string>(row[0]), static_cast<int>(std::get<std::int64_t>(row[1]))));
    EXPECT_NEAR(std::get<double>(row[2]), draw.start_xy_m.x(), 0.05);
    EXPECT_NEAR(std::get<double>(row[3]), draw.start_xy_m.y(), 0.05);
    EXPECT_NEAR(std::get<double>(row[4]), draw.start_yaw_rad, 0.05);
  }
}

TEST_F(RunnerTest, WithoutAPerturbationEveryRepeatIsTheSameEpisode) {
  Run(dir_ / "r.sqlite", 1, false, {}, {"repeats=2"});
  auto store = ResultStore::Open(dir_ / "r.sqlite", ResultStore::Access::kReadOnly);
  const auto distinct = store->Query(
      "SELECT count(DISTINCT base_x_m || ',' || base_y_m || ',' || roll_rad) FROM v_decision "
      "WHERE step = 4 GROUP BY condition, context").rows;
  ASSERT_EQ(distinct.size(), 4u);
  for (const auto& row : distinct) EXPECT_EQ(std::get<std::int64_t>(row[0]), 1);
}

TEST(PerturbationSpecTest, ABadPerturbationIsASpecErrorWithItsJsonPointer) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  auto problem = [&](const std::string& set) {
    try {
      LoadSpec(kSpec, {set}, registry);
    } catch (const ValidationError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string negative = problem("context_defaults.perturbation.state_noise.position_m=-0.01");
  EXPECT_NE(negative.find("/contexts/0/perturbation/state_noise/position_m"), std::string::npos) << negative;
  EXPECT_NE(negative.find("valid_minimal.json"), std::string::npos) << negative;
  // The fixture's terrain is 4 m square: a start 1.8 m off centre is off the map.
  const std::string off_map = problem("contexts.1.perturbation.start_xy_m=1.8");
  EXPECT_NE(off_map.find("/contexts/1/perturbation/start_xy_m"), std::string::npos) << off_map;
  EXPECT_NE(off_map.find("on the map"), std::string::npos) << off_map;
  EXPECT_EQ(problem("context_defaults.perturbation.start_xy_m=0.1"), "accepted");
  // A patch position given as a range needs repeats that redraw the
  // terrain, and shifted strips must not be able to overlap.
  const std::string one = R"(contexts.0.patches=[{"x_from_m":1.0,"x_to_m":1.5,"friction":0.3,"x_shift_m":0.2}])";
  const std::string fixed_terrain = problem(one);
  EXPECT_NE(fixed_terrain.find("/contexts/0/patches/0/x_shift_m"), std::string::npos) << fixed_terrain;
  EXPECT_NE(fixed_terrain.find("redraw_terrain"), std::string::npos) << fixed_terrain;
  const std::string redraw = "contexts.0.perturbation.redraw_terrain=true";
  try {
    LoadSpec(kSpec, {one, redraw}, registry);
  } catch (const ValidationError& e) {
    ADD_FAILURE() << "a shifted patch with redraw_terrain was refused: " << e.what();
  }
  try {
    LoadSpec(kSpec,
             {R"(contexts.0.patches=[{"x_from_m":1.0,"x_to_m":1.5,"friction":0.3,"x_shift_m":0.2},)"
              R"({"x_from_m":1.8,"x_to_m":2.0,"friction":0.5,"x_shift_m":0.2}])",
              redraw},
             registry);
    ADD_FAILURE() << "strips that a shift can make overlap were accepted";
  } catch (const ValidationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/contexts/0/patches/1/x_from_m"), std::string::npos) << what;
    EXPECT_NE(what.find("under any shift of either, i.e. >= 1.9"), std::string::npos) << what;
  }
}

TEST(PerturbationTest, APatchGivenAsARangeMovesWithinItPerRepeat) {
  TerrainContext c;
  c.patches.push_back(GroundPatch{.x_from_m = 1.0, .x_to_m = 1.5, .friction = 0.3});
  c.patches.push_back(GroundPatch{.x_from_m = 3.0, .x_to_m = 3.4, .friction = 0.5});
  c.patches[0].x_shift_m = 0.25;
  Perturbation p;
  p.redraw_terrain = true;
  std::set<double> starts;
  for (int repeat = 0; repeat < 20; ++repeat) {
    const PerturbationDraw d = DrawPerturbation(p, PerturbationSeed(7, "c", repeat));
    const TerrainContext w = WalkedContext(c, d);
    const double shift = PatchShift_m(d, 0, 0.25);
    EXPECT_LE(std::abs(shift), 0.25);
    EXPECT_DOUBLE_EQ(w.patches[0].x_from_m, 1.0 + shift);  // both ends together
    EXPECT_DOUBLE_EQ(w.patches[0].x_to_m, 1.5 + shift);
    EXPECT_EQ(w.patches[1].x_from_m, 3.0);  // no range: where it is given
    EXPECT_EQ(w.terrain.seed, d.terrain_seed);
    EXPECT_EQ(PatchShift_m(d, 0, 0.25), shift);  // the repeat's own, every time
    starts.insert(w.patches[0].x_from_m);
  }
  EXPECT_EQ(starts.size(), 20u);
  // Without a terrain redraw nothing moves.
  p.redraw_terrain = false;
  const PerturbationDraw kept = DrawPerturbation(p, PerturbationSeed(7, "c", 0));
  EXPECT_EQ(PatchShift_m(kept, 0, 0.25), 0.0);
  EXPECT_EQ(WalkedContext(c, kept).patches[0].x_from_m, 1.0);
}

}  // namespace
}  // namespace tracer
