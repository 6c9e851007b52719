// What an episode stores of the Interaction layer is what the layer
// computed, and an Interaction model rebuilt from the database sees exactly
// the history the episode loop held: for every decision, z from the rebuilt
// history equals the stored z, the model's prediction equals the stored r̂,
// and the stored response_error is ResponseError of the two.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "analysis/interaction/interaction.h"
#include "core/experiment/runner.h"
#include "core/interaction/dataset.h"
#include "core/interaction/fit.h"
#include "core/model/portable_random.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

// A model fitted on made-up data: what it predicts does not matter here,
// only that the stored signals are its own.
ResponseModel MadeUpModel() {
  SplitMix64 rng(3);
  ResponseDataset d;
  for (int e = 0; e < 8; ++e) {
    ResponseEpisode ep;
    for (int t = 0; t < 12; ++t) {
      ResponseSampleRow r;
      r.theta.v_x_mps = rng.Uniform01() * 0.4;
      r.theta.body_height_m = 0.22 + 0.1 * rng.Uniform01();
      r.observation.v_B_mps.x() = rng.Uniform01() * 0.3;
      r.observation.base_height_m = 0.25 + 0.05 * rng.Uniform01();
      r.observation.height_scan_m.assign(9, 0.01 * rng.Uniform01());
      for (double& v : r.response.values) v = rng.Uniform01();
      ep.rows.push_back(r);
    }
    d.episodes.push_back(ep);
  }
  return FitResponseModel(d, {"bilinear", 2, 1.0});
}

TEST(StoredSignalsTest, StoredZPredictionAndErrorAreTheModelsOwn) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_signals_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ResponseModelFile f;
  f.model = MadeUpModel();
  const fs::path model_file = dir / "model.json";
  SaveResponseModel(f, model_file);
  const ResponseModelFile model = LoadResponseModel(model_file);

  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const ExperimentSpec spec =
      LoadSpec(fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/interaction_signals.json",
               {"conditions.0.interaction.params.file=\"" + model_file.string() + "\"",
                "conditions.1.interaction.params.file=\"" + model_file.string() + "\"",
                "conditions.3.interaction.params.file=\"" + model_file.string() + "\""},
               registry);
  RunOptions o;
  o.db = dir / "run.sqlite";
  o.jobs = 2;
  ASSERT_EQ(RunSweep(spec, registry, o).ran, 8);

  auto store = ResultStore::Open(o.db, ResultStore::Access::kReadOnly);
  const QueryResult rows = store->Query(
      "SELECT v.condition, v.episode_id, v.step, v.rhat_v_forward_mps, v.rhat_power_W, v.rhat_sinkage_m, "
      "v.response_error FROM v_decision v ORDER BY v.episode_id, v.step");
  const ResponseDataset data = LoadResponseDataset(o.db);
  std::size_t checked = 0, with_history = 0, checked_persistence = 0;
  std::size_t r = 0;
  for (const ResponseEpisode& ep : data.episodes)
    for (std::size_t i = 0; i < ep.rows.size(); ++i, ++r) {
      ASSERT_LT(r, rows.rows.size());
      const auto& row = rows.rows[r];
      ASSERT_EQ(std::get<std::int64_t>(row[1]), ep.rows[i].episode_id);
      const std::string condition = std::get<std::string>(row[0]);
      if (condition == "none") {
        EXPECT_TRUE(std::holds_alternative<std::monostate>(row[6])) << "no prediction, no error";
        EXPECT_TRUE(ep.rows[i].stored_z.empty());
        continue;
      }
      if (condition == "persistence") {
        // r̂_t = r_{t−1} as realised (the model's μ_r at the first decision), on the model's σ.
        ResponsePrediction p;
        p.sigma = model.model.response_sigma;
        p.r_hat = i > 0 ? ep.rows[i - 1].response.values : model.model.response_mean;
        EXPECT_NEAR(std::get<double>(row[3]), p.r_hat[0], 1e-12);
        EXPECT_NEAR(std::get<double>(row[4]), p.r_hat[4], 1e-12 * (1 + std::abs(p.r_hat[4])));
        EXPECT_NEAR(std::get<double>(row[6]), ResponseError(p, ep.rows[i].response), 1e-9);
        EXPECT_TRUE(ep.rows[i].stored_z.empty());
        ++checked_persistence;
        continue;
      }
      const bool history = condition == "history";
      const std::vector<double> z =
          history ? model.model.Encode(ep.HistoryAt(i, model.model.history_intervals)) : std::vector<double>{};
      ASSERT_EQ(ep.rows[i].stored_z.size(), z.size());
      for (std::size_t k = 0; k < z.size(); ++k) EXPECT_NEAR(ep.rows[i].stored_z[k], z[k], 1e-9) << k;
      const ResponsePrediction p = model.model.Predict(z, ep.rows[i].observation, ep.rows[i].theta);
      EXPECT_NEAR(std::get<double>(row[3]), p.r_hat[0], 1e-9);
      EXPECT_NEAR(std::get<double>(row[4]), p.r_hat[4], 1e-9 * (1 + std::abs(p.r_hat[4])));
      EXPECT_NEAR(std::get<double>(row[5]), p.r_hat[5], 1e-9);
      EXPECT_NEAR(std::get<double>(row[6]), ResponseError(p, ep.rows[i].response), 1e-9);
      ++checked;
      if (history && i > 0) ++with_history;
    }
  EXPECT_EQ(r, rows.rows.size());
  EXPECT_GE(checked, 20u);
  EXPECT_GE(with_history, 8u);  // rows whose z came from a non-empty history
  EXPECT_GE(checked_persistence, 10u);

  // The report's means are the stored errors' means; `none` is not a row.
  const analysis::InteractionReport report =
      analysis::ComputeInteraction(*store, analysis::LoadStudy(*store, analysis::SelectExperiment(*store, {})));
  EXPECT_EQ(report.conditions, (std::vector<std::string>{"history", "no_history", "persistence"}));
  for (const std::string c : {"history", "no_history", "persistence"}) {
    const QueryResult mean = store->Query(
        "SELECT avg(response_error) FROM v_decision WHERE condition = :c", {{":c", SqlValue(c)}});
    EXPECT_NEAR(report.mean_error.at(c), std::get<double>(mean.rows[0][0]), 1e-12) << c;
  }
  // Each component's mean |r̂ − r| is the stored rows' (one query per
  // condition, independent of the report's code path); families by context.
  for (const std::string c : {"history", "persistence"}) {
    const QueryResult q = store->Query(
        "SELECT avg(abs(rhat_power_W - r_power_W)), avg(abs(rhat_sinkage_m - r_sinkage_m)) FROM v_decision "
        "WHERE condition = :c AND response_error IS NOT NULL",
        {{":c", SqlValue(c)}});
    const std::vector<double>& e = report.component_errors.by_condition.at(c);
    ASSERT_EQ(e.size(), 6u);
    EXPECT_NEAR(e[4], std::get<double>(q.rows[0][0]), 1e-9) << c;
    EXPECT_NEAR(e[5], std::get<double>(q.rows[0][1]), 1e-12) << c;
  }
  ASSERT_EQ(report.families.size(), 2u);  // flat ground, and compliant ground
  EXPECT_EQ(report.families[1].family, "compliance");
  EXPECT_EQ(report.families[1].contexts, 1);
  // history against each baseline, over the two contexts.
  ASSERT_EQ(report.against.size(), 2u);
  EXPECT_EQ(report.against[0].baseline, "no_history");
  EXPECT_EQ(report.against[1].baseline, "persistence");
  EXPECT_EQ(report.against[0].lower + report.against[0].higher + report.against[0].ties, 2);
  EXPECT_EQ(report.against[1].lower + report.against[1].higher + report.against[1].ties, 2);
  EXPECT_EQ(report.probe_condition, "history");
  EXPECT_EQ(report.boundaries, 0);  // no patches in these contexts
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer
