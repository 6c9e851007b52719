#include "core/learning/policy_network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "core/common/error.h"
#include "core/common/json_params.h"
#include "core/plugin/registry.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
using policy::PolicyNetwork;

const fs::path kTiny = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/policies/tiny_policy.json";

Observation SampleObservation() {
  Observation o;
  o.goal_B_m = {2.0, 0.3};
  o.goal_distance_m = std::hypot(2.0, 0.3);
  o.v_B_mps = {0.2, 0.01, 0.0};
  o.w_B_radps = {0.0, 0.02, 0.1};
  o.roll_rad = 0.03;
  o.pitch_rad = -0.02;
  o.base_height_m = 0.28;
  o.height_scan_m = {0.01, 0.02, 0.0, -0.01, 0.0, 0.01, 0.02, 0.03, 0.01};
  o.previous_action.v_x_mps = 0.25;
  return o;
}

LayerPtr<StrategyLayer> MakePlugin(PluginRegistry& registry) {
  registry.Resolve("policy", LayerKind::kStrategy);
  auto s = registry.CreateAs<StrategyLayer>("policy");
  const nlohmann::json params = {{"file", kTiny.string()}};
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&params, "", "", &issues);
  s->VisitParams(reader);
  LayerConfig config;
  s->Configure(config);
  return s;
}

TEST(PolicyPluginTest, IsAPureFunctionOfItsInputs) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  auto a = MakePlugin(registry);
  auto b = MakePlugin(registry);
  const Observation o = SampleObservation();
  const Conditioning beta({0.7, 0.15, 0.15});
  const StrategyAction first = a->Act(o, {}, beta, {});
  // Other calls in between must not change the answer (no hidden state).
  a->Act(SampleObservation(), {}, Conditioning({0.15, 0.15, 0.7}), {});
  const StrategyAction again = a->Act(o, {}, beta, {});
  const StrategyAction other = b->Act(o, {}, beta, {});
  EXPECT_EQ(first.v_x_mps, again.v_x_mps);
  EXPECT_EQ(first.omega_z_radps, again.omega_z_radps);
  EXPECT_EQ(first.body_height_m, again.body_height_m);
  EXPECT_EQ(first.v_x_mps, other.v_x_mps);
  EXPECT_EQ(first.body_height_m, other.body_height_m);
}

TEST(PolicyPluginTest, BetaReachesTheOutput) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  auto s = MakePlugin(registry);
  const Observation o = SampleObservation();
  const std::vector<Conditioning> anchors = {Conditioning::Balanced(), Conditioning({0.70, 0.15, 0.15}),
                                             Conditioning({0.15, 0.70, 0.15}), Conditioning({0.15, 0.15, 0.70})};
  std::vector<Eigen::Vector3d> out;
  for (const auto& beta : anchors) {
    const StrategyAction a = s->Act(o, {}, beta, {});
    out.push_back({a.v_x_mps, a.omega_z_radps, a.body_height_m});
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = i + 1; j < out.size(); ++j) EXPECT_GT((out[i] - out[j]).norm(), 1e-6) << i << " vs " << j;
}

TEST(PolicyNetworkTest, OutputStaysInsideTheActionBoundsOfEveryComponent) {
  for (const policy::ActionSpace& space : {policy::ActionSpace::Paper(), policy::ActionSpace::Gait()}) {
    PolicyNetwork p({8}, space);
    // Large random weights saturate the squashing in both directions.
    std::mt19937 rng(3);
    std::normal_distribution<double> normal(0.0, 50.0);
    Eigen::VectorXd theta(p.num_parameters());
    for (int i = 0; i < theta.size(); ++i) theta(i) = normal(rng);
    p.SetParameters(theta);
    Observation o = SampleObservation();
    int saturated_low = 0, saturated_high = 0;
    for (double goal : {-1e3, -2.0, 0.5, 3.0, 1e3}) {
      o.goal_B_m = {goal, -goal};
      for (const auto& beta : {Conditioning({1, 0, 0}), Conditioning({0, 1, 0}), Conditioning({0, 0, 1})}) {
        const StrategyAction a = p.Act(policy::Features(o, beta));
        for (const policy::ActionComponent& c : space.components) {
          const std::optional<double> v = policy::ActionValue(a, c.name);
          ASSERT_TRUE(v.has_value()) << c.name << " is output but unset";
          EXPECT_GE(*v, c.lower) << c.name;
          EXPECT_LE(*v, c.upper) << c.name;
          saturated_low += *v < c.lower + 1e-3 * (c.upper - c.lower);
          saturated_high += *v > c.upper - 1e-3 * (c.upper - c.lower);
        }
      }
    }
    // The bounds were reached, not merely never approached.
    EXPECT_GT(saturated_low, 0);
    EXPECT_GT(saturated_high, 0);
  }
}

TEST(PolicyNetworkTest, ZeroWeightsGiveTheMiddleOfTheBounds) {
  const PolicyNetwork p({8}, policy::ActionSpace::Paper());
  const StrategyAction a = p.Act(policy::Features(SampleObservation(), Conditioning::Balanced()));
  EXPECT_DOUBLE_EQ(a.v_x_mps, 0.25);
  EXPECT_DOUBLE_EQ(a.omega_z_radps, 0.0);
  EXPECT_DOUBLE_EQ(a.body_height_m, 0.27);
  // A 3-D policy leaves the gait to the Execution.
  EXPECT_FALSE(a.swing_height_m.has_value());
  EXPECT_FALSE(a.gait_period_s.has_value());
  EXPECT_FALSE(a.duty_factor.has_value());
  const PolicyNetwork g({}, policy::ActionSpace::Gait());
  const StrategyAction b = g.Act(policy::Features(SampleObservation(), Conditioning::Balanced()));
  EXPECT_DOUBLE_EQ(b.v_x_mps, 0.25);
  EXPECT_DOUBLE_EQ(b.swing_height_m.value(), 0.10);
  EXPECT_DOUBLE_EQ(b.gait_period_s.value(), 0.5);
  EXPECT_DOUBLE_EQ(b.duty_factor.value(), 0.65);
}

TEST(PolicyNetworkTest, AGaitPolicyFileDeclaresItsComponentsAndRoundTrips) {
  PolicyNetwork p({}, policy::ActionSpace::Gait());
  Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(p.num_parameters(), -0.3, 0.3);
  p.SetParameters(theta);
  const nlohmann::json j = p.ToJson();
  EXPECT_EQ(j["action_bounds"]["components"],
            nlohmann::json({"v_x_mps", "omega_z_radps", "body_height_m", "swing_height_m", "gait_period_s",
                            "duty_factor"}));
  const PolicyNetwork q = PolicyNetwork::FromJson(j, "memory");
  EXPECT_EQ(q.action_space(), policy::ActionSpace::Gait());
  const Eigen::VectorXd f = policy::Features(SampleObservation(), Conditioning({0.15, 0.7, 0.15}));
  EXPECT_EQ(p.Act(f).duty_factor, q.Act(f).duty_factor);
  EXPECT_EQ(p.Act(f).swing_height_m, q.Act(f).swing_height_m);
  EXPECT_EQ(p.num_parameters(), 27 * 6 + 6);
}

TEST(PolicyNetworkTest, AFileWithoutComponentsIsThePaperAction) {
  nlohmann::json j = PolicyNetwork::FromFile(kTiny).ToJson();
  j["action_bounds"].erase("components");
  EXPECT_EQ(PolicyNetwork::FromJson(j, "memory").action_space().names(), policy::ActionSpace::Paper().names());
}

TEST(PolicyNetworkTest, ActionSpacesAreKnownByName) {
  EXPECT_EQ(policy::ActionSpace::Named("paper"), policy::ActionSpace::Paper());
  EXPECT_EQ(policy::ActionSpace::Named("gait"), policy::ActionSpace::Gait());
  EXPECT_THROW(policy::ActionSpace::Named("gaits"), InputError);
  // The shipped spaces lie inside what the nmpc Execution accepts without
  // clamping (nmpc_controller.cc: period [0.2, 2] s, duty [0.3, 0.95]).
  for (const policy::ActionComponent& c : policy::ActionSpace::Gait().components) {
    if (c.name == "gait_period_s") {
      EXPECT_TRUE(c.lower >= 0.2 && c.upper <= 2.0);
    }
    if (c.name == "duty_factor") {
      EXPECT_TRUE(c.lower >= 0.3 && c.upper <= 0.95);
    }
  }
}

TEST(PolicyNetworkTest, FileRoundTripPreservesBehaviourAndParameters) {
  const PolicyNetwork p = PolicyNetwork::FromFile(kTiny);
  const PolicyNetwork q = PolicyNetwork::FromJson(p.ToJson(), "memory");
  EXPECT_EQ((p.Parameters() - q.Parameters()).norm(), 0.0);
  const Eigen::VectorXd f = policy::Features(SampleObservation(), Conditioning::Balanced());
  EXPECT_EQ(p.Act(f).v_x_mps, q.Act(f).v_x_mps);
  EXPECT_EQ(p.num_parameters(), 27 * 4 + 4 + 4 * 3 + 3);
}

std::string ErrorOf(nlohmann::json j);

TEST(PolicyNetworkTest, BadActionComponentsAreRefusedWithThePath) {
  const nlohmann::json good = PolicyNetwork({}, policy::ActionSpace::Gait()).ToJson();
  nlohmann::json j = good;
  j["action_bounds"]["components"][4] = "stride_length_m";
  EXPECT_NE(ErrorOf(j).find("broken.json: /action_bounds/components: expected the Θ fields"), std::string::npos)
      << ErrorOf(j);
  EXPECT_NE(ErrorOf(j).find("'stride_length_m' is not a component of Θ"), std::string::npos) << ErrorOf(j);
  j = good;
  std::swap(j["action_bounds"]["components"][3], j["action_bounds"]["components"][5]);
  EXPECT_NE(ErrorOf(j).find("out of the order"), std::string::npos) << ErrorOf(j);
  j = good;
  j["action_bounds"]["components"] = {"v_x_mps", "body_height_m", "omega_z_radps"};
  j["action_bounds"]["lower"] = {0.0, 0.2, -0.5};
  j["action_bounds"]["upper"] = {0.5, 0.3, 0.5};
  EXPECT_NE(ErrorOf(j).find("component 1 must be omega_z_radps"), std::string::npos) << ErrorOf(j);
  j = good;
  j["action_bounds"]["upper"][5] = 0.99;  // duty factor beyond what every Execution accepts
  EXPECT_NE(ErrorOf(j).find("component 'duty_factor' bounds [0.55, 0.99] outside the range every Execution accepts "
                            "[0.3, 0.95]"),
            std::string::npos)
      << ErrorOf(j);
  j = good;
  j["action_bounds"]["lower"].erase(5);
  EXPECT_NE(ErrorOf(j).find("/action_bounds/lower: expected an array of 6 numbers"), std::string::npos) << ErrorOf(j);
  j = good;
  j["action_bounds"]["components"] = "gait";
  EXPECT_NE(ErrorOf(j).find("/action_bounds/components: expected an array of 3 to 6 names"), std::string::npos)
      << ErrorOf(j);
}

std::string ErrorOf(nlohmann::json j) {
  try {
    PolicyNetwork::FromJson(j, "broken.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The residual action (policy_network.h, ResidualForm): with zero weights a
// residual policy is the steered constant command it is trained around,
// checked against the `steered` Strategy plugin itself over goals on every
// side, inside and beyond its yaw-rate limit.
StrategyAction SteeredNominal() {
  StrategyAction n;
  n.v_x_mps = 0.3;
  n.body_height_m = 0.28;
  n.swing_height_m = 0.1;
  n.gait_period_s = 0.5;
  n.duty_factor = 0.6;
  return n;
}

TEST(ResidualPolicyTest, ZeroWeightsAreTheSteeredCommandItIsTrainedAround) {
  const PolicyNetwork p({}, policy::ActionSpace::ResidualAround(SteeredNominal(), "memory"));
  PluginRegistry registry({fs::path(TRACER_PLUGIN_DIR)});
  registry.Resolve("steered", LayerKind::kStrategy);
  auto steered = registry.CreateAs<StrategyLayer>("steered");
  const nlohmann::json params = {{"v_x_mps", 0.3},       {"body_height_m", 0.28}, {"swing_height_m", 0.1},
                                 {"gait_period_s", 0.5}, {"duty_factor", 0.6}};
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&params, "", "", &issues);
  steered->VisitParams(reader);
  ASSERT_TRUE(issues.empty());
  steered->Configure(LayerConfig{});
  int saturated = 0;
  for (const Eigen::Vector2d& goal : {Eigen::Vector2d(3.0, 0.0), Eigen::Vector2d(2.0, 0.3), Eigen::Vector2d(2.0, -0.1),
                                     Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(-1.0, -0.2)}) {
    Observation o = SampleObservation();
    o.goal_B_m = goal;
    const StrategyAction a = p.Act(policy::Features(o, Conditioning::Balanced()));
    const StrategyAction b = steered->Act(o, Task{}, Conditioning::Balanced(), InteractionLatent{});
    EXPECT_DOUBLE_EQ(a.omega_z_radps, b.omega_z_radps) << goal.transpose();
    EXPECT_DOUBLE_EQ(a.v_x_mps, 0.3);
    EXPECT_DOUBLE_EQ(a.body_height_m, 0.28);
    EXPECT_DOUBLE_EQ(a.swing_height_m.value(), 0.1);
    EXPECT_DOUBLE_EQ(a.gait_period_s.value(), 0.5);
    EXPECT_DOUBLE_EQ(a.duty_factor.value(), 0.6);
    saturated += std::abs(a.omega_z_radps) == 0.5;
  }
  EXPECT_DOUBLE_EQ(p.Act(policy::Features(SampleObservation(), Conditioning::Balanced())).omega_z_radps,
                   std::atan2(0.3, 2.0));
  EXPECT_EQ(saturated, 2);  // (1, 1) and (−1, −0.2) are beyond the ±0.5 rad/s limit
}

TEST(ResidualPolicyTest, OutputsStayWithinTheHalfWidthsAndTheRobotNeverStandsStill) {
  const policy::ActionSpace space = policy::ActionSpace::ResidualAround(SteeredNominal(), "memory");
  PolicyNetwork p({}, space);
  const Eigen::VectorXd f = policy::Features(SampleObservation(), Conditioning::Balanced());
  const double bearing = std::atan2(0.3, 2.0);
  for (const double sign : {-1.0, 1.0}) {
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(p.num_parameters());
    theta.tail(space.size()).setConstant(sign * 50.0);  // the biases: tanh saturates
    p.SetParameters(theta);
    const StrategyAction a = p.Act(f);
    EXPECT_NEAR(a.v_x_mps, 0.3 + sign * 0.15, 1e-9);
    EXPECT_GE(a.v_x_mps, 0.1);
    EXPECT_NEAR(a.omega_z_radps, bearing + sign * 0.15, 1e-9);
    EXPECT_NEAR(a.body_height_m, 0.28 + sign * 0.03, 1e-9);
    EXPECT_NEAR(a.swing_height_m.value(), 0.1 + sign * 0.04, 1e-9);
    EXPECT_NEAR(a.gait_period_s.value(), 0.5 + sign * 0.1, 1e-9);
    // the duty factor's −0.07 meets the action's lower bound 0.55 first
    EXPECT_NEAR(a.duty_factor.value(), std::clamp(0.6 + sign * 0.07, 0.55, 0.75), 1e-9);
  }
  // Near a bound the clip holds: a nominal at v_x 0.15 saturates at 0.1, not 0.
  StrategyAction slow = SteeredNominal();
  slow.v_x_mps = 0.15;
  PolicyNetwork q({}, policy::ActionSpace::ResidualAround(slow, "memory"));
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(q.num_parameters());
  theta.tail(6).setConstant(-50.0);
  q.SetParameters(theta);
  EXPECT_DOUBLE_EQ(q.Act(f).v_x_mps, 0.1);
}

TEST(ResidualPolicyTest, AResidualPolicyFileRoundTripsAndABrokenOneIsRefusedWithThePath) {
  PolicyNetwork p({}, policy::ActionSpace::ResidualAround(SteeredNominal(), "memory"));
  Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(p.num_parameters(), -0.01, 0.01);
  p.SetParameters(theta);
  const PolicyNetwork q = PolicyNetwork::FromJson(p.ToJson(), "memory");
  EXPECT_EQ(q.action_space(), p.action_space());
  const Eigen::VectorXd f = policy::Features(SampleObservation(), Conditioning::Balanced());
  EXPECT_EQ(q.Act(f).omega_z_radps, p.Act(f).omega_z_radps);
  EXPECT_EQ(q.Act(f).duty_factor, p.Act(f).duty_factor);
  nlohmann::json j = p.ToJson();
  j["action_bounds"]["residual"]["half_width"][2] = -0.01;
  EXPECT_NE(ErrorOf(j).find("residual half width of 'body_height_m' must be in [0, upper − lower]"),
            std::string::npos)
      << ErrorOf(j);
  j = p.ToJson();
  j["action_bounds"]["residual"]["nominal"][0] = 0.05;  // below v_x's floor of 0.1
  EXPECT_NE(ErrorOf(j).find("residual nominal of 'v_x_mps' 0.05 outside its bounds [0.1, 0.5]"), std::string::npos)
      << ErrorOf(j);
  j = p.ToJson();
  j["action_bounds"]["residual"]["nominal"].erase(5);
  EXPECT_NE(ErrorOf(j).find("broken.json: /action_bounds/residual/nominal: expected an array of 6 numbers"),
            std::string::npos)
      << ErrorOf(j);
  j = p.ToJson();
  j["action_bounds"]["residual"].erase("heading_gain_per_s");
  EXPECT_NE(ErrorOf(j).find("/action_bounds/residual/heading_gain_per_s: expected required key"), std::string::npos)
      << ErrorOf(j);
  StrategyAction no_gait = SteeredNominal();
  no_gait.duty_factor.reset();
  try {
    policy::ActionSpace::ResidualAround(no_gait, "nominal.json");
    ADD_FAILURE() << "a nominal without a duty factor was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nominal.json: /duty_factor: expected the nominal's duty_factor"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(policy::ActionSpace::Named("residual"), InputError);
  // A nominal the residual action cannot hold (v_x below its floor of 0.1
  // m/s) is refused with the file and the JSON pointer.
  StrategyAction crawling = SteeredNominal();
  crawling.v_x_mps = 0.05;
  try {
    policy::ActionSpace::ResidualAround(crawling, "nominal.json");
    ADD_FAILURE() << "a nominal below the residual action's v_x floor was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nominal.json: /v_x_mps: expected a value in [0.1, 0.5] (the residual "
                                         "action's bounds), found 0.05"),
              std::string::npos)
        << e.what();
  }
  // A zero yaw half width: ω_z is the heading term whatever the weights.
  PolicyNetwork still({}, policy::ActionSpace::ResidualAround(SteeredNominal(), "memory", 0.0));
  Eigen::VectorXd big = Eigen::VectorXd::Constant(still.num_parameters(), 5.0);
  still.SetParameters(big);
  EXPECT_DOUBLE_EQ(still.Act(f).omega_z_radps, std::atan2(0.3, 2.0));
  EXPECT_GT(still.Act(f).v_x_mps, 0.3) << "the other components still move";
}

TEST(PolicyNetworkTest, BrokenFilesNameThePathExpectedAndFound) {
  const nlohmann::json good = PolicyNetwork::FromFile(kTiny).ToJson();
  nlohmann::json j = good;
  j["format"] = "tracer-policy-v0";
  EXPECT_NE(ErrorOf(j).find("broken.json: /format: expected \"tracer-policy-v1\""), std::string::npos) << ErrorOf(j);
  j = good;
  j["layers"][0]["b"].erase(0);
  EXPECT_NE(ErrorOf(j).find("/layers/0/b: expected an array of 4 numbers"), std::string::npos) << ErrorOf(j);
  j = good;
  j["observation"]["std"][3] = 0.0;
  EXPECT_NE(ErrorOf(j).find("/observation/std/3: expected a positive number"), std::string::npos) << ErrorOf(j);
  j = good;
  j["layers"][1]["W"][2][1] = "x";
  EXPECT_NE(ErrorOf(j).find("/layers/1/W/2/1: expected a finite number"), std::string::npos) << ErrorOf(j);
  j = good;
  j.erase("features");
  EXPECT_NE(ErrorOf(j).find("/features: expected required key"), std::string::npos) << ErrorOf(j);
  EXPECT_THROW(PolicyNetwork::FromFile("/nonexistent/policy.json"), InputError);
}

// docs/reliability.md, "Fuzzing": a short policy file must not
// make the parser allocate a huge network before reading its weights, and a
// width must not wrap around int.
TEST(PolicyNetworkTest, OversizedOrWrappingWidthsAreRefusedBeforeAllocating) {
  nlohmann::json j = PolicyNetwork::FromFile(kTiny).ToJson();
  j["hidden"] = std::vector<int>(64, 4096);  // 64 x 4096^2 doubles = 8 GiB if allocated
  EXPECT_NE(ErrorOf(j).find("/hidden: expected layer widths giving at most 16777216 parameters"), std::string::npos)
      << ErrorOf(j);
  j["hidden"] = {4294967300ULL};  // 2^32 + 4: get<int>() would read 4
  EXPECT_NE(ErrorOf(j).find("/hidden/0: expected a width in [1, 4096]"), std::string::npos) << ErrorOf(j);
}

}  // namespace
}  // namespace tracer
