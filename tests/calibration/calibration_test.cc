// The calibrated Objective's pieces against values worked out by hand: Ω_η
// and its reference, the context descriptor on terrain with a closed form,
// the regret model on synthetic data with a planted optimum, its file, and
// the `calibrated` plugin picking the argmin of a known model.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/calibration/context_descriptor.h"
#include "core/calibration/fit.h"
#include "core/calibration/outcome.h"
#include "core/calibration/regret_model.h"
#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/json_params.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"

namespace tracer::calibration {
namespace {

namespace fs = std::filesystem;

PhysicalOutcome Goal(double t, double a, double e) { return {true, t, a, e}; }

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("calibration_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

TEST(OmegaTest, NormalisedOutcomeAndOmegaMatchHandValues) {
  const NormalisedOutcome j = Normalise(Goal(10.0, 0.02, 400.0), Goal(8.0, 0.025, 500.0));
  EXPECT_DOUBLE_EQ(j[0], 1.25);
  EXPECT_DOUBLE_EQ(j[1], 0.8);
  EXPECT_DOUBLE_EQ(j[2], 0.8);
  EXPECT_DOUBLE_EQ(Omega({0.5, 0.25, 0.25}, j), 0.625 + 0.2 + 0.2);
  EXPECT_DOUBLE_EQ(Omega({1, 0, 0}, j), 1.25);
  // The reference itself scores 1 for every η.
  EXPECT_DOUBLE_EQ(Omega({0.2, 0.3, 0.5}, Normalise(Goal(8, 0.025, 500), Goal(8, 0.025, 500))), 1.0);
}

TEST(OmegaTest, AGoalReachingComponentIsCappedAtTheFailurePenalty) {
  const NormalisedOutcome j = Normalise(Goal(8.0, 0.1, 500.0), Goal(8.0, 0.02, 500.0));  // 5 × the attitude
  EXPECT_EQ(j[1], kFailedComponent);
  EXPECT_EQ(j[0], 1.0);
}

TEST(OmegaTest, AFailedEpisodeScoresTheFailurePenaltyWhateverItsNumbers) {
  PhysicalOutcome fell = Goal(2.0, 0.5, 10.0);
  fell.reached_goal = false;
  const NormalisedOutcome j = Normalise(fell, Goal(8.0, 0.025, 500.0));
  for (double x : j) EXPECT_EQ(x, kFailedComponent);
  EXPECT_DOUBLE_EQ(Omega({0.1, 0.6, 0.3}, j), kFailedComponent);
}

TEST(OmegaTest, RefusesAPreferenceOffTheSimplexAndAnUnusableReference) {
  const NormalisedOutcome j{1, 1, 1};
  EXPECT_THROW(Omega({0.5, 0.5, 0.5}, j), InvariantError);
  EXPECT_THROW(Omega({1.2, -0.2, 0.0}, j), InvariantError);
  PhysicalOutcome timeout = Goal(8, 0.02, 500);
  timeout.reached_goal = false;
  EXPECT_THROW(Normalise(Goal(8, 0.02, 500), timeout), InvariantError);
}

TEST(OmegaTest, ReferenceIsBalancedWhenItReachedTheGoalElseTheMedianOfThoseThatDid) {
  const std::vector<PhysicalOutcome> all = {Goal(9, 0.03, 300), Goal(11, 0.01, 500), {}, Goal(10, 0.02, 900)};
  const auto balanced = ContextReference(Goal(12, 0.04, 600), all);
  ASSERT_TRUE(balanced);
  EXPECT_EQ(balanced->completion_time_s, 12);
  const auto median = ContextReference(PhysicalOutcome{}, all);  // Balanced did not reach the goal
  ASSERT_TRUE(median);
  EXPECT_EQ(median->completion_time_s, 10);
  EXPECT_EQ(median->attitude_rms_rad, 0.02);
  EXPECT_EQ(median->energy_J, 500);
  const auto even = ContextReference(std::nullopt, {Goal(9, 0.03, 300), Goal(11, 0.01, 500)});
  EXPECT_DOUBLE_EQ(even->completion_time_s, 10);
  EXPECT_FALSE(ContextReference(std::nullopt, {PhysicalOutcome{}}).has_value());
}

TerrainContext Context(const std::string& json) {
  TerrainContext ctx;
  const nlohmann::json j = nlohmann::json::parse(json);
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&j, "test", "", &issues);
  ctx.VisitParams(reader);
  EXPECT_TRUE(issues.empty()) << (issues.empty() ? "" : issues[0].ToString());
  return ctx;
}

std::vector<double> Describe(const TerrainContext& ctx) {
  return ContextDescriptor(TerrainMap::FromContext(ctx), ctx.Features(), {0, 0}, {3, 0});
}

TEST(ContextDescriptorTest, FlatGroundSlopeAndPatchesHaveTheirClosedForms) {
  const std::vector<double> flat = Describe(Context(R"({"name":"f","terrain":{"type":"flat"},"payload_kg":5})"));
  ASSERT_EQ(flat.size(), ContextDescriptorNames().size());
  EXPECT_NEAR(flat[0], 0.0, 1e-12);
  EXPECT_NEAR(flat[1], 0.0, 1e-12);
  EXPECT_NEAR(flat[2], 0.0, 1e-12);
  EXPECT_EQ(flat[3], 1.0);
  EXPECT_EQ(flat[4], 0.0);
  EXPECT_EQ(flat[5], 5.0);

  // A plane rising at 0.15 rad after the 0.5 m landing: on the 3 m path
  // the straight line rises at g = tan(0.15) (3 − 0.5) / 3; the heights
  // about it are −g s on the landing and fall linearly from −g L to 0 after
  // it, whose RMS is g L / √3; the largest step is tan(0.15) × 2 cm.
  const std::vector<double> slope = Describe(Context(R"({"name":"s","terrain":{"type":"slope","slope_rad":0.15}})"));
  const double g = std::tan(0.15) * 2.5 / 3.0;
  EXPECT_NEAR(slope[0], std::atan(g), 1e-3);
  EXPECT_NEAR(slope[1], g * 0.5 / std::sqrt(3.0), 1e-3);
  EXPECT_NEAR(slope[2], std::tan(0.15) * 0.02, 5e-4);

  const std::vector<double> patch = Describe(Context(
      R"({"name":"p","terrain":{"type":"flat"},"friction":0.8,"patches":[{"x_from_m":1,"x_to_m":1.5,"friction":0.2,"contact_stiffness_Npm":2000,"contact_damping_Nspm":50}]})"));
  EXPECT_EQ(patch[3], 0.2);
  EXPECT_NEAR(patch[4], 1e3 / 2000.0, 1e-12);
}

TEST(ContextDescriptorTest, StairsShowTheirStepHeight) {
  const std::vector<double> stairs = Describe(
      Context(R"({"name":"st","terrain":{"type":"stairs","step_height_m":0.05,"step_depth_m":0.3}})"));
  EXPECT_NEAR(stairs[2], 0.05, 0.01);
  EXPECT_GT(stairs[0], 0.0);
}

// A planted optimum: one informative feature x (path_slope_rad's slot), the
// others constant. Ĵ_time(c, b) = 1 + 0.1 (b − 2) x_c: for x > 0 candidate 0
// is fastest, for x < 0 candidate 4; stability and energy are flat.
CalibrationTable Planted(const std::vector<double>& xs) {
  CalibrationTable t;
  for (int b = 0; b < 5; ++b) t.candidates.push_back({"c" + std::to_string(b), {b / 4.0, 1 - b / 4.0, 0.0}, ""});
  for (std::size_t c = 0; c < xs.size(); ++c) {
    t.contexts.push_back("x" + std::to_string(c));
    t.features.push_back({xs[c], 0.01, 0.0, 1.0, 0.0, 0.0});
    std::vector<NormalisedOutcome> row;
    for (int b = 0; b < 5; ++b) row.push_back({1 + 0.1 * (b - 2) * xs[c], 1.0, 1.0});
    t.outcome.push_back(row);
    t.reference.push_back(Goal(10, 0.02, 500));
  }
  return t;
}

const std::vector<double> kTrainX = {-0.3, -0.2, -0.1, -0.05, 0.05, 0.1, 0.2, 0.3};

TEST(RegretModelTest, RidgeAndNearestNeighboursRecoverThePlantedOptimum) {
  const CalibrationTable train = Planted(kTrainX);
  const std::array<double, 3> motion{1, 0, 0};
  for (const RegretModelChoice& choice : {RegretModelChoice{"ridge", 0.01, 1}, RegretModelChoice{"knn", 0, 2}}) {
    SCOPED_TRACE(choice.Label());
    const RegretModel m = FitRegretModel(train, choice);
    for (double x : {-0.25, -0.15, 0.15, 0.25}) {
      const std::vector<double> f = {x, 0.01, 0.0, 1.0, 0.0, 0.0};
      EXPECT_EQ(m.Select(f, motion), x > 0 ? 0u : 4u) << "x = " << x;
      const std::vector<double> r = m.Regrets(f, motion);
      EXPECT_EQ(*std::min_element(r.begin(), r.end()), 0.0);
    }
  }
  // Ridge recovers the planted outcome itself.
  const RegretModel ridge = FitRegretModel(train, {"ridge", 1e-6, 1});
  EXPECT_NEAR(ridge.Predict({0.15, 0.01, 0, 1, 0, 0}, 3)[0], 1 + 0.1 * 1 * 0.15, 1e-4);
}

TEST(RegretModelTest, TheContextFreeMeanCannotFollowTheContext) {
  const RegretModel mean = FitRegretModel(Planted(kTrainX), {"mean", 0, 1});
  const std::array<double, 3> motion{1, 0, 0};
  // The mean over symmetric x is flat in b: one pick whatever the context.
  EXPECT_EQ(mean.Select({-0.25, 0.01, 0, 1, 0, 0}, motion), mean.Select({0.25, 0.01, 0, 1, 0, 0}, motion));
  const CalibrationTable test = Planted({-0.25, 0.25});
  const double ridge_regret = test.Regret(0, FitRegretModel(Planted(kTrainX), {"ridge", 0.01, 1}).Select(test.features[0], motion), motion) +
                              test.Regret(1, FitRegretModel(Planted(kTrainX), {"ridge", 0.01, 1}).Select(test.features[1], motion), motion);
  const double mean_regret = test.Regret(0, mean.Select(test.features[0], motion), motion) +
                             test.Regret(1, mean.Select(test.features[1], motion), motion);
  EXPECT_DOUBLE_EQ(ridge_regret, 0.0);
  EXPECT_GT(mean_regret, 0.09);
}

TEST(RegretModelTest, TheTableOracleAndRegretAreTheArgminAndTheGap) {
  const CalibrationTable t = Planted({0.2});
  EXPECT_EQ(t.Oracle(0, {1, 0, 0}), 0u);
  EXPECT_NEAR(t.Regret(0, 4, {1, 0, 0}), 0.1 * 4 * 0.2, 1e-12);
  EXPECT_EQ(t.Regret(0, 0, {1, 0, 0}), 0.0);
  // Stability and energy are flat: every candidate is optimal, ties go first.
  EXPECT_EQ(t.Oracle(0, {0, 1, 0}), 0u);
  EXPECT_EQ(t.Regret(0, 3, {0, 0, 1}), 0.0);
}

TEST(RegretModelTest, DirectRegressionAndAnchorPickFollowTheirDefinitions) {
  const CalibrationTable train = Planted(kTrainX);
  // β = η: the candidate nearest to η.
  EXPECT_EQ(AnchorPick(train, {1.0, 0.0, 0.0}), 4u);
  EXPECT_EQ(AnchorPick(train, {0.45, 0.55, 0.0}), 2u);
  // The oracle's β is (0, 1, 0) for x > 0 and (1, 0, 0) for x < 0: a linear
  // fit snapped to the nearest candidate gets both ends.
  const DirectBetaRegression direct(train, {{1, 0, 0}}, 0.01);
  EXPECT_EQ(direct.Pick({0.3, 0.01, 0, 1, 0, 0}, 0), 0u);
  EXPECT_EQ(direct.Pick({-0.3, 0.01, 0, 1, 0, 0}, 0), 4u);
}

TEST(RegretModelTest, TheFeasibleSetLeavesOutCandidatesThatRarelyReachedTheGoal) {
  // Candidate 0 is the fastest wherever it walks but falls in six of the
  // eight training contexts: with B = candidates reaching the goal in at
  // least half of them it is never offered, and its regret is infinite.
  CalibrationTable train = Planted(kTrainX);
  for (std::size_t c = 0; c < 6; ++c) train.outcome[c][0] = {kFailedComponent, kFailedComponent, kFailedComponent};
  for (std::size_t c = 6; c < 8; ++c) train.outcome[c][0] = {0.5, 1.0, 1.0};
  const std::vector<double> uphill = {0.3, 0.01, 0, 1, 0, 0};
  const RegretModel all = FitRegretModel(train, {"knn", 0, 2, 0.0});
  const RegretModel feasible = FitRegretModel(train, {"knn", 0, 2, 0.5});
  EXPECT_EQ(all.Select(uphill, {1, 0, 0}), 0u);  // its two goal-reaching neighbours are the uphill ones
  EXPECT_EQ(feasible.feasible, (std::vector<bool>{false, true, true, true, true}));
  EXPECT_NE(feasible.Select(uphill, {1, 0, 0}), 0u);
  EXPECT_TRUE(std::isinf(feasible.Regrets(uphill, {1, 0, 0})[0]));
  EXPECT_THROW(FitRegretModel(train, {"knn", 0, 2, 1.01}), InputError);
}

TEST(RegretModelTest, FileRoundTripKeepsEveryPrediction) {
  for (const RegretModelChoice& choice :
       {RegretModelChoice{"ridge", 0.1, 1}, RegretModelChoice{"knn", 0, 3}, RegretModelChoice{"mean", 0, 1},
        RegretModelChoice{"joint", 0.1, 1, 0.0, 2, 0.5}, RegretModelChoice{"joint", 0.1, 1, 0.0, 1, 0.0}}) {
    SCOPED_TRACE(choice.Label());
    RegretModelFile f;
    f.model = FitRegretModel(Planted(kTrainX), choice);
    f.provenance = {{"test", true}};
    const fs::path p = Scratch("model_" + choice.model_class + std::to_string(choice.beta_degree) + ".json");
    SaveRegretModel(f, p);
    const RegretModelFile back = LoadRegretModel(p);
    EXPECT_EQ(back.model.choice.Label(), choice.Label());
    EXPECT_EQ(back.provenance, f.provenance);
    EXPECT_EQ(back.sha256.size(), 64u);
    for (double x : {-0.2, 0.07})
      for (std::size_t b = 0; b < 5; ++b) {
        const std::vector<double> feat = {x, 0.01, 0, 1, 0, 0};
        EXPECT_EQ(back.model.Predict(feat, b), f.model.Predict(feat, b));
      }
  }
}

TEST(JointRegretModelTest, FeaturesAreTheInterceptPhiTheBetaMonomialsAndTheirProducts) {
  const Eigen::VectorXd phi = (Eigen::VectorXd(2) << 2.0, -1.0).finished();
  // Degree 2: b = [β_M, β_S, β_M², β_M β_S, β_S²].
  const Eigen::VectorXd psi = JointFeatures(phi, {0.5, 0.2, 0.3}, 2);
  const std::vector<double> b = {0.5, 0.2, 0.25, 0.1, 0.04};
  ASSERT_EQ(psi.size(), 1 + 2 + 5 + 2 * 5);
  EXPECT_EQ(psi(0), 1.0);
  EXPECT_EQ(psi(1), 2.0);
  EXPECT_EQ(psi(2), -1.0);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(psi(3 + i), b[i]);
    EXPECT_DOUBLE_EQ(psi(8 + i), 2.0 * b[i]);
    EXPECT_DOUBLE_EQ(psi(13 + i), -1.0 * b[i]);
  }
  EXPECT_EQ(JointFeatures(phi, {0.5, 0.2, 0.3}, 1).size(), 1 + 2 + 2 + 2 * 2);
}

TEST(JointRegretModelTest, ACandidateLeftOutOfTrainingIsPredictedFromItsNeighboursInBeta) {
  // Planted: Ĵ_time = 1 + 0.1 (4 β_M − 2) x, linear in β_M x — in the span
  // of the joint features. Without the middle candidate in training, the
  // joint model still predicts it; a per-candidate ridge cannot.
  CalibrationTable train = Planted(kTrainX);
  CalibrationTable without_middle = train;
  without_middle.candidates.erase(without_middle.candidates.begin() + 2);
  for (auto& row : without_middle.outcome) row.erase(row.begin() + 2);
  RegretModel m = FitRegretModel(without_middle, {"joint", 1e-9, 1, 0.0, 1, 0.0});
  m.candidates = train.candidates;  // predict over the full set
  m.feasible.assign(5, true);
  for (double x : {-0.25, 0.15}) {
    const std::vector<double> f = {x, 0.01, 0, 1, 0, 0};
    EXPECT_NEAR(m.Predict(f, 2)[0], 1.0, 1e-6) << x;
    EXPECT_NEAR(m.Predict(f, 3)[0], 1 + 0.1 * x, 1e-6) << x;
    EXPECT_EQ(m.Select(f, {1, 0, 0}), x > 0 ? 0u : 4u);
  }
  EXPECT_TRUE(std::isnan(m.GoalProbability({0.1, 0.01, 0, 1, 0, 0}, 0)));
}

TEST(JointRegretModelTest, TheGoalModelOfAConstantShareIsThatShare) {
  // The logistic maximum-likelihood fit with only an intercept left (every
  // other weight penalised away) is logit(mean share): the closed form.
  CalibrationTable t = Planted(kTrainX);
  t.repeats = 4;
  t.goal_share.assign(t.contexts.size(), std::vector<double>(5, 0.75));
  t.goal_outcome = t.outcome;
  const RegretModel m = FitRegretModel(t, {"joint", 1e-9, 1, 0.0, 1, 1e9});
  for (std::size_t b = 0; b < 5; ++b) EXPECT_NEAR(m.GoalProbability({0.2, 0.01, 0, 1, 0, 0}, b), 0.75, 1e-6);
  // The expectation mixes the goal-reaching outcome with the failure score.
  const double goal_time = FitRegretModel(t, {"joint", 1e-9, 1, 0.0, 1, 0.0}).Predict({0.2, 0.01, 0, 1, 0, 0}, 1)[0];
  EXPECT_NEAR(m.Predict({0.2, 0.01, 0, 1, 0, 0}, 1)[0], 0.75 * goal_time + 0.25 * kFailedComponent, 1e-6);
}

TEST(JointRegretModelTest, TheGoalModelSteersAwayFromACandidateThatFailsOnSteepGround) {
  // Candidate 0 is the fastest everywhere it walks, but fails where x > 0.15.
  // The goal model learns where; the expected outcome then prefers another
  // candidate there and keeps candidate 0 elsewhere.
  CalibrationTable t;
  for (int b = 0; b < 5; ++b) t.candidates.push_back({"c" + std::to_string(b), {b / 4.0, 1 - b / 4.0, 0.0}, ""});
  for (int c = 0; c < 21; ++c) {
    const double x = -0.3 + 0.03 * c;
    t.contexts.push_back("x" + std::to_string(c));
    t.features.push_back({x, 0.01, 0.0, 1.0, 0.0, 0.0});
    std::vector<NormalisedOutcome> mean, goal;
    std::vector<double> share;
    for (int b = 0; b < 5; ++b) {
      const NormalisedOutcome j = {0.8 + 0.05 * b, 1.0, 1.0};
      const bool fails = b == 0 && x > 0.15;
      goal.push_back(j);
      share.push_back(fails ? 0.0 : 1.0);
      mean.push_back(fails ? NormalisedOutcome{kFailedComponent, kFailedComponent, kFailedComponent} : j);
    }
    t.outcome.push_back(mean);
    t.goal_outcome.push_back(goal);
    t.goal_share.push_back(share);
  }
  t.repeats = 1;
  const RegretModel m = FitRegretModel(t, {"joint", 0.01, 1, 0.0, 2, 0.01});
  EXPECT_LT(m.GoalProbability({0.27, 0.01, 0, 1, 0, 0}, 0), 0.1);
  EXPECT_GT(m.GoalProbability({-0.2, 0.01, 0, 1, 0, 0}, 0), 0.9);
  EXPECT_EQ(m.Select({-0.2, 0.01, 0, 1, 0, 0}, {1, 0, 0}), 0u);
  EXPECT_NE(m.Select({0.27, 0.01, 0, 1, 0, 0}, {1, 0, 0}), 0u);
}

TEST(LeaveOneContextOutTest, EachContextIsPredictedWithoutItself) {
  // knn k = 1: a context's own row would give regret 0; left out, its
  // nearest other context decides. x = -0.3 and +0.3 at the ends of a
  // symmetric set pick from -0.2 and 0.2: the right side, regret 0 for
  // every context; with the middle pair ±0.05 replaced by one context at
  // 0 … the pairing below gives a hand-computable regret.
  const CalibrationTable pool = Planted({-0.3, 0.1, 0.3});
  // Left out: -0.3 → nearest 0.1 → picks candidate 0, best is 4:
  //   regret 0.1·4·0.3 = 0.12. 0.1 → nearest 0.3 → candidate 0: 0.
  //   0.3 → nearest 0.1 → candidate 0: 0. Mean over three contexts: 0.04.
  const OutOfSampleScore s = LeaveOneContextOut({"knn", 0, 1}, pool, {{1, 0, 0}});
  EXPECT_NEAR(s.regret.mean, 0.04, 1e-12);
  ASSERT_EQ(s.curse.n, 3);
  // The neighbour's Ĵ is the prediction: at -0.3 it predicts 1 − 0.2·0.1 =
  // 0.98 and realises 1 − 0.2·(−0.3) = 1.06 (the curse); at 0.1 it predicts
  // 0.94 and realises 0.98, at 0.3 predicts 0.98 and realises 0.94.
  EXPECT_NEAR(s.curse.mean_predicted, (0.98 + 0.94 + 0.98) / 3, 1e-12);
  EXPECT_NEAR(s.curse.mean_realised, (1.06 + 0.98 + 0.94) / 3, 1e-12);
  // Ridge on the planted linear outcome needs no neighbour: regret 0.
  EXPECT_NEAR(LeaveOneContextOut({"ridge", 1e-6, 1}, Planted(kTrainX), {{1, 0, 0}}).regret.mean, 0.0, 1e-12);
}

TEST(CalibrationTableTest, PoolPrefixesNamesAndRefusesOtherCandidates) {
  const CalibrationTable a = Planted({0.1, 0.2}), b = Planted({-0.1});
  const CalibrationTable pool = CalibrationTable::Pool(a, "train", b, "validation");
  EXPECT_EQ(pool.contexts, (std::vector<std::string>{"train/x0", "train/x1", "validation/x0"}));
  EXPECT_EQ(pool.GoalShare(2, 3), 1.0);
  EXPECT_EQ(pool.Without(1).contexts, (std::vector<std::string>{"train/x0", "validation/x0"}));
  EXPECT_EQ(pool.Only(1).features.front(), a.features[1]);
  CalibrationTable other = b;
  other.candidates[1].beta = {0.3, 0.7, 0.0};
  EXPECT_THROW(CalibrationTable::Pool(a, "train", other, "validation"), InputError);
}

void ExpectBadFile(const std::string& edit_key, const nlohmann::json& value, const std::string& pointer) {
  RegretModelFile f;
  f.model = FitRegretModel(Planted(kTrainX), {"ridge", 0.1, 1});
  const fs::path p = Scratch("bad.json");
  SaveRegretModel(f, p);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(p));
  j[nlohmann::json::json_pointer(edit_key)] = value;
  std::ofstream(p) << j.dump();
  try {
    LoadRegretModel(p);
    FAIL() << "accepted " << edit_key << " = " << value.dump();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(pointer), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
  }
}

TEST(RegretModelTest, ABadModelFileIsRefusedWithTheFileAndTheJsonPointer) {
  ExpectBadFile("/candidates/0/beta", nlohmann::json::array({0.5, 0.5, 0.5}), "/candidates/0/beta");
  ExpectBadFile("/model_class", "forest", "/model_class");
  ExpectBadFile("/feature_scale/2", -1.0, "/feature_scale/2");
  ExpectBadFile("/weights/1", nlohmann::json::array(), "/weights/1");
  ExpectBadFile("/feature_names/0", "slope", "/feature_names");
  ExpectBadFile("/feasible", nlohmann::json::array({false, false, false, false, false}), "/feasible");
  ExpectBadFile("/feasible/1", 1, "/feasible/1");
}

TEST(CalibratedPluginTest, PicksTheArgminOfAKnownModelForTheEpisodesContext) {
  // A model whose time outcome falls with the path's slope for candidate 0
  // and rises for candidate 4: uphill contexts get candidate 0's β.
  RegretModelFile f;
  f.model = FitRegretModel(Planted(kTrainX), {"ridge", 0.01, 1});
  const fs::path model = Scratch("plugin_model.json");
  SaveRegretModel(f, model);

  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  registry.LoadFile(fs::path(TRACER_PLUGIN_DIR) / "tracer_calibrated.so");
  LayerPtr<ObjectiveLayer> objective = registry.CreateAs<ObjectiveLayer>("calibrated");
  const nlohmann::json params = {{"file", model.string()}};
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&params, "test", "/objective/params", &issues);
  objective->VisitParams(reader);
  ASSERT_TRUE(issues.empty());
  const RobotModel robot = RobotModel::FromUrdfFile(fs::path(TRACER_SOURCE_DIR) / "experiments/robots/go2.urdf");
  LayerConfig config;
  config.robot = &robot;
  objective->Configure(config);

  for (double slope : {0.2, -0.2}) {
    const TerrainContext ctx = Context(R"({"name":"s","terrain":{"type":"slope","slope_rad":)" +
                                       std::to_string(slope) + "}}");
    const TerrainMap map = TerrainMap::FromContext(ctx);
    EpisodeSetup setup;
    setup.terrain = &map;
    setup.context = ctx.Features();
    setup.task.p_W_goal_m = {3.0, 0.0};
    objective->Reset(setup);
    const Conditioning beta = objective->Select(setup.task, Preference({1, 0, 0}), setup.context);
    const std::vector<double> features = ContextDescriptor(map, setup.context, {0, 0}, {3, 0});
    const std::size_t want = f.model.Select(features, {1, 0, 0});
    EXPECT_EQ(want, slope > 0 ? 0u : 4u);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(beta.weights()[k], f.model.candidates[want].beta[k]);
    // Deterministic: the same episode gives the same β.
    objective->Reset(setup);
    EXPECT_EQ(objective->Select(setup.task, Preference({1, 0, 0}), setup.context).weights(), beta.weights());
  }
}

}  // namespace
}  // namespace tracer::calibration
