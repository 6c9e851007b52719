// Strategy authority over every commanded component of Θ, against closed
// forms on a database built by hand.
#include "analysis/strategy/strategy.h"
#include "analysis/strategy/seed_spread.h"
#include "analysis/strategy/training_curves.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/common/cells.h"
#include "core/common/error.h"
#include "synthetic_db.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;
using testing::AddEpisode;
using testing::AddExperiment;
using testing::Episode;
using testing::FlatContext;
using testing::kTable1Conditions;

// Raw value of a gait-space component whose normalised value is `n`.
double Raw(double lower, double upper, double n) { return lower + (n + 1.0) / 2.0 * (upper - lower); }

class StrategyAuthorityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_strategy_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    store_ = ResultStore::Open(dir_ / "s.sqlite", ResultStore::Access::kReadWrite);
  }
  void TearDown() override {
    store_.reset();
    fs::remove_all(dir_);
  }
  fs::path dir_;
  std::unique_ptr<ResultStore> store_;
};

// In both contexts every component sits mid-range except: Motion raises the
// swing apex by +0.5 (normalised), Energy lowers it by 0.5, Stability raises
// the duty factor by 0.5; Fixed commands the swing apex's upper bound.
TEST_F(StrategyAuthorityTest, GaitDirectionsPcaAndSaturationMatchTheirClosedForms) {
  const auto ids = AddExperiment(*store_, "gait", "g", kTable1Conditions, {FlatContext("A"), FlatContext("B")});
  for (const char* ctx : {"A", "B"})
    for (const std::string& k : kTable1Conditions) {
      Episode ep;
      ep.condition = k;
      ep.context = ctx;
      ep.v_x = 0.25, ep.omega_z = 0.0, ep.h = 0.27, ep.period = 0.5, ep.duty = 0.65, ep.swing = 0.10;
      if (k == "motion") ep.swing = Raw(0.04, 0.16, 0.5);
      if (k == "energy") ep.swing = Raw(0.04, 0.16, -0.5);
      if (k == "stability") ep.duty = Raw(0.55, 0.75, 0.5);
      if (k == "fixed") ep.swing = 0.16;
      AddEpisode(*store_, ids, ep);
    }
  const StrategyAuthority s = ComputeStrategyAuthority(*store_, LoadStudy(*store_, SelectExperiment(*store_, {})));
  ASSERT_EQ(s.components.size(), 6u);
  EXPECT_EQ(s.components[3], "swing_height_m");
  EXPECT_EQ(s.n_points, 8);
  const Eigen::VectorXd e_swing = Eigen::VectorXd::Unit(6, 3), e_duty = Eigen::VectorXd::Unit(6, 5);
  EXPECT_NEAR((s.directions.at("motion") - 0.5 * e_swing).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s.directions.at("energy") + 0.5 * e_swing).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s.directions.at("stability") - 0.5 * e_duty).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.cos_m_e, -1.0, 1e-9);
  EXPECT_NEAR(s.cos_m_s, 0.0, 1e-9);
  // Sums of squares about the mean: swing 2 (0.25 + 0.25) = 1, duty
  // 2 (3 · 0.125² + 0.375²) = 0.375, uncorrelated.
  EXPECT_NEAR(s.explained_ratio(0), 1.0 / 1.375, 1e-9);
  EXPECT_NEAR(s.explained_ratio(1), 0.375 / 1.375, 1e-9);
  EXPECT_NEAR(std::abs(s.pc1(3)), 1.0, 1e-9);
  // The two contexts are alike, so every bootstrap resample refits the same
  // points: PC1's interval is the point itself.
  EXPECT_NEAR(s.pc1_share_ci95[0], 1.0 / 1.375, 1e-9);
  EXPECT_NEAR(s.pc1_share_ci95[1], 1.0 / 1.375, 1e-9);
  // d_motion(swing) is +0.5 in both contexts: the interval is [0.5, 0.5],
  // the exact Wilcoxon p of two positive differences is 2 · 1/4, and Holm
  // over the table's 18 tests caps it at 1; a component no objective moves
  // has only zero differences (p 1).
  const PairedComparison& swing = s.direction_stats.at("motion")[3];
  EXPECT_EQ(swing.n, 2);
  EXPECT_NEAR(swing.mean_difference, 0.5, 1e-12);
  EXPECT_NEAR(swing.ci95[0], 0.5, 1e-12);
  EXPECT_NEAR(swing.ci95[1], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(swing.wilcoxon_p, 0.5);
  EXPECT_DOUBLE_EQ(swing.holm_p, 1.0);
  EXPECT_DOUBLE_EQ(s.direction_stats.at("motion")[0].wilcoxon_p, 1.0);
  // Fixed sits on the swing apex's upper bound in every decision; nobody else does.
  for (const auto& u : s.use) {
    EXPECT_EQ(u.n_decisions, 4);
    EXPECT_DOUBLE_EQ(u.at_bound[3], u.condition == "fixed" ? 1.0 : 0.0) << u.condition;
    EXPECT_DOUBLE_EQ(u.at_bound[0], 0.0) << u.condition;
  }
  EXPECT_NE(RenderStrategyMarkdown(s).find("| motion | +0.000 | +0.000 | +0.000 | +0.500 | +0.000 | +0.000 |"),
            std::string::npos)
      << RenderStrategyMarkdown(s);
  // Like for like: the contexts are alike, so centring per context changes
  // nothing; PR = 1 / (r_1² + r_2²); [v_x, ω_z, h_body] never vary here.
  ASSERT_EQ(s.views.size(), 4u);
  const double pr = 1.0 / (std::pow(1.0 / 1.375, 2) + std::pow(0.375 / 1.375, 2));
  for (int i : {0, 1}) {
    EXPECT_EQ(s.views[i].components, "all");
    EXPECT_EQ(s.views[i].dimension, 6);
    EXPECT_NEAR(s.views[i].pc1_share, 1.0 / 1.375, 1e-9);
    EXPECT_NEAR(s.views[i].participation_ratio, pr, 1e-9);
  }
  EXPECT_EQ(s.views[1].centring, "per context");
  EXPECT_EQ(s.views[2].dimension, 3);
  EXPECT_TRUE(std::isnan(s.views[2].pc1_share)) << "no variance: no PC1 to report";
}

TEST(ParticipationRatioTest, CountsTheDirectionsTheVarianceSpreadsOver) {
  EXPECT_DOUBLE_EQ(ParticipationRatio(Eigen::Vector3d(1.0, 0.0, 0.0)), 1.0);
  EXPECT_DOUBLE_EQ(ParticipationRatio(Eigen::Vector2d(0.5, 0.5)), 2.0);
  EXPECT_NEAR(ParticipationRatio(Eigen::Vector3d::Constant(1.0 / 3)), 3.0, 1e-12);
}

// Two contexts that differ only by an offset of v_x: pooled, the offset is
// a direction of its own; centred per context it vanishes and what is left is
// one context's own spread, whose PCA is closed form: Motion +0.4 in v_x,
// Energy −0.4 in h_body (normalised) → equal variances, PC1 share 1/2 and
// PR 2 in 3-D.
TEST_F(StrategyAuthorityTest, CentringPerContextRemovesWhatOnlyTheContextsChange) {
  const auto ids = AddExperiment(*store_, "offset", "o", kTable1Conditions, {FlatContext("A"), FlatContext("B")});
  for (const char* ctx : {"A", "B"})
    for (const std::string& k : kTable1Conditions) {
      Episode ep;
      ep.condition = k;
      ep.context = ctx;
      ep.v_x = (std::string(ctx) == "A" ? 0.2 : 0.3) + (k == "motion" ? 0.1 : 0.0);
      ep.h = k == "energy" ? 0.25 : 0.27;
      AddEpisode(*store_, ids, ep);
    }
  const StrategyAuthority s = ComputeStrategyAuthority(*store_, LoadStudy(*store_, SelectExperiment(*store_, {})));
  ASSERT_EQ(s.views.size(), 2u) << "a 3-D Strategy has one component set";
  // Within a context (normalised): v_x −0.1, +0.3, −0.1, −0.1 and h +0.1,
  // +0.1, +0.1, −0.3 about their means → sums of squares 0.12 each, cross
  // product +0.04 per context: eigenvalues 0.16 and 0.08 of the 2 × 2 block.
  EXPECT_EQ(s.views[1].centring, "per context");
  EXPECT_NEAR(s.views[1].pc1_share, 0.16 / 0.24, 1e-9);
  EXPECT_NEAR(s.views[1].participation_ratio, 1.0 / (std::pow(2.0 / 3, 2) + std::pow(1.0 / 3, 2)), 1e-9);
  EXPECT_GT(s.views[0].pc1_share, s.views[1].pc1_share) << "pooled, the context offset adds to v_x's share";
}

TEST_F(StrategyAuthorityTest, AThreeComponentStrategyIsAnalysedOverItsThreeComponents) {
  const auto ids = AddExperiment(*store_, "paper", "p", kTable1Conditions, {FlatContext("A")});
  for (const std::string& k : kTable1Conditions) {
    Episode ep;
    ep.condition = k;
    ep.context = "A";
    ep.v_x = k == "motion" ? 0.4 : 0.25;
    ep.h = 0.27;
    AddEpisode(*store_, ids, ep);
  }
  const StrategyAuthority s = ComputeStrategyAuthority(*store_, LoadStudy(*store_, SelectExperiment(*store_, {})));
  EXPECT_EQ(s.components, (std::vector<std::string>{"v_x_mps", "omega_z_radps", "body_height_m"}));
  // Normalised over [0, 0.5]: 0.4 → 0.6, 0.25 → 0.
  EXPECT_NEAR(s.directions.at("motion")(0), 0.6, 1e-9);
  EXPECT_NEAR(s.explained_ratio(0), 1.0, 1e-9);
}

TEST(SeedSpreadTest, EachFigureGetsItsMeanSampleSdAndRange) {
  SeedRun a{"seed7", "e", 30, 36, {8, 6, 9}, {9, 9, 9}, 0.50, 0.80};
  SeedRun b{"seed8", "e", 24, 36, {9, 4, 9}, {9, 9, 9}, 0.60, 0.90};
  SeedRun c{"seed9", "e", 27, 36, {7, 5, 8}, {9, 9, 9}, 0.70, 0.70};
  const SeedSpread s = ComputeSeedSpread({a, b, c});
  ASSERT_EQ(s.figures.size(), 6u);
  const SeedFigure& goal = s.figures[0];
  EXPECT_NEAR(goal.mean, 0.75, 1e-12);                 // (30 + 24 + 27) / 108
  EXPECT_NEAR(goal.sd, 1.0 / 12, 1e-12);  // values 30/36, 24/36, 27/36: deviations ±1/12 and 0
  EXPECT_EQ(s.figures[1].values, (std::vector<double>{8, 9, 7}));
  EXPECT_DOUBLE_EQ(s.figures[1].mean, 8.0);
  EXPECT_DOUBLE_EQ(s.figures[1].sd, 1.0);
  EXPECT_DOUBLE_EQ(s.figures[2].min, 4.0);
  EXPECT_DOUBLE_EQ(s.figures[2].max, 6.0);
  EXPECT_NEAR(s.figures[4].sd, 0.1, 1e-12);
  EXPECT_NE(RenderSeedSpreadMarkdown(s).find("| Interface I motion: C̄ lowered vs Balanced (contexts) | 8 | 9 | 7 | "
                                             "8.000 | 1.000 | 7 | 9 |"),
            std::string::npos)
      << RenderSeedSpreadMarkdown(s);
  EXPECT_THROW(ComputeSeedSpread({}), InputError);
}

TEST_F(StrategyAuthorityTest, ASeedRunReadsGoalsInterfaceICountsAndPc1FromItsDatabase) {
  const auto ids = AddExperiment(*store_, "gait", "g", kTable1Conditions, {FlatContext("A"), FlatContext("B")});
  for (const char* ctx : {"A", "B"})
    for (const std::string& k : kTable1Conditions) {
      Episode ep;
      ep.condition = k;
      ep.context = ctx;
      ep.c_m = k == "motion" ? 0.2 : 0.3;  // Motion lowers C̄_M in both contexts
      if (k == "energy" && std::string(ctx) == "A") ep.outcome = EpisodeOutcome::kFall;
      ep.swing = k == "motion" ? 0.13 : 0.10;
      AddEpisode(*store_, ids, ep);
    }
  const SeedRun r = ReadSeedRun(*store_, "one");
  EXPECT_EQ(r.anchor_goals, 7);  // Balanced and the three anchors, 2 contexts each, one fall
  EXPECT_EQ(r.anchor_episodes, 8);
  EXPECT_EQ(r.interface1_better, (std::vector<int>{2, 0, 0}));
  EXPECT_EQ(r.interface1_compared, (std::vector<int>{2, 2, 2}));
  const StrategyAuthority s = ComputeStrategyAuthority(*store_, LoadStudy(*store_, SelectExperiment(*store_, {})));
  EXPECT_DOUBLE_EQ(r.pc1_share, s.explained_ratio(0));
}

// The training-curve report reads each iteration's row and counts the
// rollouts that reached the goal from the rollout rows; one run per
// database, and one line per run in each panel of the figure.
TEST_F(StrategyAuthorityTest, TrainingCurvesCountGoalsPerIterationAndDrawOneLinePerRun) {
  EXPECT_THROW(ReadTrainingCurve(*store_, "empty"), InputError);
  const std::int64_t run = store_->FindOrInsertTrainingRun("train_hand", "{}", std::string(64, 'a'), "ARS V2-t", "{}", "abc");
  for (int it = 0; it < 3; ++it) {
    TrainingIterationRecord r{it, -10.0 + it, -1.0, -20.0, 4, it, 0, 0.1, 2.5};
    std::vector<TrainingRolloutRecord> rollouts;
    for (int k = 0; k < 4; ++k) {
      TrainingRolloutRecord x;
      x.rollout = k;
      x.direction = k / 2;
      x.sign = k % 2 ? -1 : 1;
      x.context = "c";
      x.beta = {1.0 / 3, 1.0 / 3, 1.0 / 3};
      x.outcome = k <= it ? EpisodeOutcome::kGoal : EpisodeOutcome::kFall;  // it + 1 goals
      rollouts.push_back(x);
    }
    store_->WriteTrainingIteration(run, r, rollouts);
  }
  const TrainingCurve c = ReadTrainingCurve(*store_, "seed_x");
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.run_name, "train_hand");
  for (int it = 0; it < 3; ++it) {
    EXPECT_EQ(c.points[it].goals, it + 1);
    EXPECT_EQ(c.points[it].episodes, 4);
    EXPECT_EQ(c.points[it].falls, it);
    EXPECT_DOUBLE_EQ(c.points[it].mean_return, -10.0 + it);
  }
  const std::string md = RenderTrainingMarkdown({c});
  EXPECT_NE(md.find("| seed_x | train_hand | 3 | 8 | 1/4 / 3/4 | -10.0 / -8.0 / -8.0 |"), std::string::npos) << md;
  TrainingCurve other = c;
  other.label = "seed_y";
  const std::string svg = RenderTrainingSvg({c, other});
  std::size_t paths = 0;
  for (std::size_t at = svg.find("<path"); at != std::string::npos; at = svg.find("<path", at + 1)) ++paths;
  EXPECT_EQ(paths, 4u) << "two panels × two runs";
  EXPECT_NE(svg.find("seed_y"), std::string::npos);
}

}  // namespace
}  // namespace tracer::analysis
