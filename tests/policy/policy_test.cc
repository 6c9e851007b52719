#include "core/learning/policy_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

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

TEST(PolicyNetworkTest, OutputStaysInsideTheActionBounds) {
  PolicyNetwork p = PolicyNetwork::FromFile(kTiny);
  p.SetParameters(p.Parameters() * 50.0);  // saturate
  Observation o = SampleObservation();
  o.goal_distance_m = 1e6;
  for (const auto& beta : {Conditioning({1, 0, 0}), Conditioning({0, 0, 1})}) {
    const StrategyAction a = p.Act(policy::Features(o, beta));
    EXPECT_GE(a.v_x_mps, p.bounds().lower(0));
    EXPECT_LE(a.v_x_mps, p.bounds().upper(0));
    EXPECT_GE(a.body_height_m, p.bounds().lower(2));
    EXPECT_LE(a.body_height_m, p.bounds().upper(2));
  }
}

TEST(PolicyNetworkTest, ZeroWeightsGiveTheMiddleOfTheBounds) {
  const PolicyNetwork p({8}, policy::ActionBounds{});
  const StrategyAction a = p.Act(policy::Features(SampleObservation(), Conditioning::Balanced()));
  EXPECT_DOUBLE_EQ(a.v_x_mps, 0.25);
  EXPECT_DOUBLE_EQ(a.omega_z_radps, 0.0);
  EXPECT_DOUBLE_EQ(a.body_height_m, 0.27);
}

TEST(PolicyNetworkTest, FileRoundTripPreservesBehaviourAndParameters) {
  const PolicyNetwork p = PolicyNetwork::FromFile(kTiny);
  const PolicyNetwork q = PolicyNetwork::FromJson(p.ToJson(), "memory");
  EXPECT_EQ((p.Parameters() - q.Parameters()).norm(), 0.0);
  const Eigen::VectorXd f = policy::Features(SampleObservation(), Conditioning::Balanced());
  EXPECT_EQ(p.Act(f).v_x_mps, q.Act(f).v_x_mps);
  EXPECT_EQ(p.num_parameters(), 27 * 4 + 4 + 4 * 3 + 3);
}

std::string ErrorOf(nlohmann::json j) {
  try {
    PolicyNetwork::FromJson(j, "broken.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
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
