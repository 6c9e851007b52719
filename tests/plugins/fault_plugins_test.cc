// The injected-fault plugins (plugins/*/fault_*), which validate the
// interventional diagnosis: each does what its README says, checked against
// the healthy plugin it corrupts. And the Interaction baseline
// `persistence`, checked against the model file whose σ it borrows.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/json_params.h"
#include "core/interaction/response_model.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = TRACER_SOURCE_DIR;

class FaultPluginsTest : public ::testing::Test {
 protected:
  template <typename L>
  LayerPtr<L> Make(const std::string& name, const nlohmann::json& params) {
    registry_.Resolve(name, L::kKind);
    LayerPtr<L> layer = registry_.CreateAs<L>(name);
    std::vector<ValidationIssue> issues;
    JsonParamReader reader(&params, name + ".json", "", &issues);
    reader.ResolveFilesAgainst(kSource);
    layer->VisitParams(reader);
    reader.ReportUnknownKeys();
    EXPECT_TRUE(issues.empty()) << issues.front().ToString();
    LayerConfig config;
    config.robot = &robot_;
    config.spec_dir = kSource;
    layer->Configure(config);
    EpisodeSetup episode;
    episode.terrain = &terrain_;
    episode.task.p_W_goal_m = {3.0, 0.0};
    episode.seed = 42;
    layer->Reset(episode);
    return layer;
  }
  static StrategyAction Command(double v_x) {
    StrategyAction a;
    a.v_x_mps = v_x;
    a.body_height_m = 0.28;
    return a;
  }
  static Observation At(double goal_x, double goal_y, double v_x) {
    Observation o;
    o.goal_B_m = {goal_x, goal_y};
    o.goal_distance_m = std::hypot(goal_x, goal_y);
    o.v_B_mps = {v_x, 0.0, 0.0};
    return o;
  }

  PluginRegistry registry_{{fs::path(TRACER_PLUGIN_DIR)}};
  RobotModel robot_ = RobotModel::FromUrdfFile(kSource / "experiments/robots/go2.urdf");
  TerrainMap terrain_ = TerrainMap::Flat();
};

TEST_F(FaultPluginsTest, ObjectiveFaultReversesThePreferencesRanksAndLeavesBalancedAlone) {
  auto reverse = Make<ObjectiveLayer>("fault_objective", nlohmann::json::object());
  const auto select = [&](ObjectiveLayer& o, std::array<double, 3> eta) {
    return o.Select({}, Preference(eta), {}).weights();
  };
  EXPECT_EQ(select(*reverse, {0.7, 0.15, 0.15}), (std::array<double, 3>{0.15, 0.15, 0.7}));
  EXPECT_EQ(select(*reverse, {0.15, 0.7, 0.15}), (std::array<double, 3>{0.15, 0.15, 0.7}));
  EXPECT_EQ(select(*reverse, {0.15, 0.15, 0.7}), (std::array<double, 3>{0.15, 0.7, 0.15}));
  EXPECT_EQ(select(*reverse, {0.5, 0.3, 0.2}), (std::array<double, 3>{0.2, 0.3, 0.5}));
  EXPECT_EQ(select(*reverse, Preference::Balanced().weights()), Conditioning::Balanced().weights());
  auto balanced = Make<ObjectiveLayer>("fault_objective", {{"mode", "balanced"}});
  EXPECT_EQ(select(*balanced, {0.7, 0.15, 0.15}), Conditioning::Balanced().weights());
}

TEST_F(FaultPluginsTest, StrategyFaultIgnoresBetaOrFreezesWhereThePolicyDoesNot) {
  const nlohmann::json file = {{"file", "experiments/policies/go2_hl.json"}};
  auto healthy = Make<StrategyLayer>("policy", file);
  nlohmann::json ignore = file, freeze = file;
  freeze["mode"] = "freeze";
  auto ignoring = Make<StrategyLayer>("fault_strategy", ignore);
  auto freezing = Make<StrategyLayer>("fault_strategy", freeze);
  const Conditioning motion({0.7, 0.15, 0.15});
  const Observation o = At(3.0, 0.0, 0.0);
  const Observation later = At(1.5, 0.4, 0.3);
  // The healthy policy answers β and the observation: the checks below can fail.
  const StrategyAction m = healthy->Act(o, {}, motion, {});
  ASSERT_NE(m.v_x_mps, healthy->Act(o, {}, Conditioning::Balanced(), {}).v_x_mps);
  ASSERT_NE(healthy->Act(later, {}, motion, {}).omega_z_radps, m.omega_z_radps);
  // ignore_beta: under β_M it commands what the policy commands under β_bal.
  EXPECT_EQ(ignoring->Act(o, {}, motion, {}).v_x_mps, healthy->Act(o, {}, Conditioning::Balanced(), {}).v_x_mps);
  // freeze: the first Θ, whatever comes next, until the next episode.
  EXPECT_EQ(freezing->Act(o, {}, motion, {}).v_x_mps, m.v_x_mps);
  const StrategyAction held = freezing->Act(later, {}, Conditioning::Balanced(), {});
  EXPECT_EQ(held.v_x_mps, m.v_x_mps);
  EXPECT_EQ(held.omega_z_radps, m.omega_z_radps);
  freezing->Reset({});
  EXPECT_EQ(freezing->Act(later, {}, motion, {}).omega_z_radps, healthy->Act(later, {}, motion, {}).omega_z_radps);
}

TEST_F(FaultPluginsTest, InteractionFaultShufflesOrReplacesTheModelsZReproducibly) {
  const std::string model = "experiments/interaction/models/go2_interaction.json";
  auto healthy = Make<InteractionLayer>("history", {{"file", model}});
  auto shuffle = Make<InteractionLayer>("fault_interaction", {{"file", model}});
  auto noise = Make<InteractionLayer>("fault_interaction", {{"file", model}, {"mode", "noise"}, {"noise_scale", 2.0}});
  // Histories whose z differ from decision to decision.
  std::vector<InteractionHistory> histories;
  for (int t = 0; t < 40; ++t) {
    InteractionHistory h;  // one interval (the shipped model's K = 1)
    h.observations.push_back(At(3.1 - 0.05 * t, 0.02 * t, 0.1 + 0.005 * t));
    h.observations.push_back(At(3.0 - 0.05 * t, 0.02 * t, 0.1 + 0.005 * t));
    h.actions.push_back(Command(0.1 + 0.005 * t));
    Response r;
    r.values = {0.1 + 0.004 * t, 0.0, 0.28, 0.01 * (t % 7), 50.0 + t, 0.001 * (t % 3)};
    h.responses.push_back(r);
    histories.push_back(h);
  }
  std::vector<std::vector<double>> truth;
  std::set<std::vector<double>> distinct;
  for (const InteractionHistory& h : histories) {
    truth.push_back(healthy->Infer(h).z);
    distinct.insert(truth.back());
  }
  ASSERT_GT(distinct.size(), 30u) << "the z of these histories do not differ: the shuffle check would be vacuous";
  const std::string sha = healthy->Infer(histories[0]).model_sha256;
  int earlier = 0;
  double sum_sq = 0.0;
  std::size_t n = 0;
  for (std::size_t t = 0; t < histories.size(); ++t) {
    const InteractionLatent s = shuffle->Infer(histories[t]);
    EXPECT_EQ(s.model_sha256, sha);
    if (t == 0) {
      EXPECT_EQ(s.z, truth[0]);
    }
    for (std::size_t u = 0; u < t; ++u) earlier += s.z == truth[u] && truth[u] != truth[t];
    const InteractionLatent z = noise->Infer(histories[t]);
    EXPECT_EQ(z.model_sha256, sha);
    for (double c : z.z) sum_sq += c * c, ++n;
  }
  EXPECT_EQ(earlier, static_cast<int>(histories.size()) - 1) << "every later z is an earlier decision's";
  // 240 N(0, 2²) draws: the sample standard deviation lies within 15 % of 2.
  EXPECT_NEAR(std::sqrt(sum_sq / static_cast<double>(n)), 2.0, 0.3);
  // The same episode seed gives the same corruption.
  auto again = Make<InteractionLayer>("fault_interaction", {{"file", model}, {"mode", "noise"}, {"noise_scale", 2.0}});
  auto first = Make<InteractionLayer>("fault_interaction", {{"file", model}, {"mode", "noise"}, {"noise_scale", 2.0}});
  EXPECT_EQ(again->Infer(histories[3]).z, first->Infer(histories[3]).z);
}

TEST_F(FaultPluginsTest, ExecutionFaultDeliversAFractionOfTheNmpcTorques) {
  auto healthy = Make<ExecutionLayer>("nmpc", nlohmann::json::object());
  auto weak = Make<ExecutionLayer>("fault_execution", {{"torque_scale", 0.25}});
  RobotState x;
  x.q_rad = robot_.home_q_rad();
  x.qd_radps = Eigen::VectorXd::Zero(robot_.num_joints());
  x.p_W_base_m = {0.0, 0.0, robot_.nominal_standing_height_m()};
  x.foot_contact = {true, true, true, true};
  const StrategyAction theta = Command(0.3);
  for (int step = 0; step < 3; ++step) {
    const Eigen::VectorXd full = healthy->Control(x, theta).tau_Nm;
    ASSERT_GT(full.norm(), 1.0) << "the nmpc holds the robot up with real torques";
    EXPECT_TRUE(weak->Control(x, theta).tau_Nm.isApprox(0.25 * full, 1e-12));
  }
  EXPECT_EQ(weak->TakeSolveRecords().size(), healthy->TakeSolveRecords().size());
}

// Persistence predicts the response of the interval just run, r_{t−1},
// with the model file's σ; with no interval run yet, the model's μ_r.
class BaselinePluginsTest : public FaultPluginsTest {};

TEST_F(BaselinePluginsTest, PersistencePredictsTheLastResponseWithTheModelsSigma) {
  const std::string model = "experiments/interaction/models/go2_interaction.json";
  const ResponseModelFile file = LoadResponseModel(kSource / model);
  auto persistence = Make<InteractionLayer>("persistence", {{"file", model}});
  EXPECT_EQ(persistence->HistoryLength(), 1);
  InteractionHistory none;
  none.observations.push_back(At(3.0, 0.0, 0.0));
  const InteractionLatent z0 = persistence->Infer(none);
  EXPECT_TRUE(z0.z.empty());
  const std::optional<ResponsePrediction> first = persistence->Predict(z0, At(3.0, 0.0, 0.0), Command(0.3));
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->r_hat, file.model.response_mean);
  EXPECT_EQ(first->sigma, file.model.response_sigma);
  InteractionHistory h;
  h.observations = {At(3.0, 0.0, 0.0), At(2.95, 0.0, 0.25)};
  h.actions.push_back(Command(0.3));
  Response last;
  last.values = {0.27, 0.01, 0.29, 0.02, 61.0, 0.004};
  h.responses.push_back(last);
  const std::optional<ResponsePrediction> p = persistence->Predict(persistence->Infer(h), h.observations.back(),
                                                                   Command(0.3));
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->r_hat, last.values);
  EXPECT_EQ(p->sigma, file.model.response_sigma);
  // Its error is ResponseError's over the model's σ: zero when nothing changed.
  EXPECT_EQ(ResponseError(*p, last), 0.0);
  Response next = last;
  next.values[4] += file.model.response_sigma[4];  // one σ more power, the rest unchanged
  EXPECT_NEAR(ResponseError(*p, next), std::sqrt(1.0 / Response::kSize), 1e-12);
}

TEST_F(BaselinePluginsTest, PrivilegedPredictsFromTheTrueContextAndModelsAreNotInterchangeable) {
  const std::string model = "experiments/interaction/models/go2_privileged.json";
  const ResponseModelFile file = LoadResponseModel(kSource / model);
  ASSERT_TRUE(file.model.privileged());
  auto privileged = Make<InteractionLayer>("privileged", {{"file", model}});
  EXPECT_EQ(privileged->HistoryLength(), 0);
  // Make resets with a default context (μ 1, rigid, no payload): z is the
  // model's encoding of exactly those properties.
  const InteractionLatent z = privileged->Infer(InteractionHistory{});
  EXPECT_EQ(z.z, file.model.EncodePrivileged({1.0, 0.0, 0.0}));
  const std::optional<ResponsePrediction> p = privileged->Predict(z, At(3.0, 0.0, 0.0), Command(0.3));
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->r_hat, file.model.Predict(z.z, At(3.0, 0.0, 0.0), Command(0.3)).r_hat);
  // Another context's properties give another prediction.
  EXPECT_NE(file.model.EncodePrivileged({0.2, 0.0, 20.0}), z.z);
  // The history plugins refuse a privileged file, the privileged plugin a history file.
  EXPECT_THROW(Make<InteractionLayer>("history", {{"file", model}}), InputError);
  EXPECT_THROW(Make<InteractionLayer>("no_history", {{"file", model}}), InputError);
  EXPECT_THROW(Make<InteractionLayer>("privileged", {{"file", "experiments/interaction/models/go2_interaction.json"}}),
               InputError);
}

}  // namespace
}  // namespace tracer
