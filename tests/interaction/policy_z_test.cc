// A policy trained with an Interaction model reads that model's z and
// refuses any other: the spec validator names the condition's strategy, and
// an episode that gets another z fails with the reason. A policy without z
// runs with any Interaction layer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "core/common/sha256.h"
#include "core/experiment/spec.h"
#include "core/learning/policy_network.h"
#include "core/plugin/registry.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
const fs::path kModel = fs::path(TRACER_SOURCE_DIR) / "experiments/interaction/models/go2_interaction.json";

class PolicyZTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_policy_z_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path WritePolicy(const policy::InteractionInput& in) {
    policy::PolicyNetwork net({}, policy::ActionSpace::Paper(), in);
    const fs::path f = dir_ / ("policy_" + std::to_string(in.z_dim) + ".json");
    std::ofstream(f) << net.ToJson().dump();
    return f;
  }

  // The fixture spec with condition 0 = `interaction` plugin and the policy.
  std::string Validate(const std::string& interaction, const fs::path& policy) {
    const std::string params = interaction == "none" ? "{}" : "{\"file\": \"" + kModel.string() + "\"}";
    try {
      LoadSpec(fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/interaction_signals.json",
               {"condition_defaults={\"objective\": {\"plugin\": \"anchor\"}}",
                "conditions=[{\"name\": \"c\", \"interaction\": {\"plugin\": \"" + interaction +
                    "\", \"params\": " + params + "}, \"strategy\": {\"plugin\": \"policy\", \"params\": {\"file\": \"" +
                    policy.string() + "\"}}}]"},
               registry_);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  PluginRegistry registry_{{fs::path(TRACER_PLUGIN_DIR)}};
};

TEST_F(PolicyZTest, APolicyTrainedWithAModelRunsOnlyWithThatModelsZ) {
  const std::string sha = Sha256FileHex(kModel);
  const fs::path with_z = WritePolicy({6, sha});
  EXPECT_EQ(Validate("history", with_z), "");
  const std::string no_z = Validate("no_history", with_z);
  EXPECT_NE(no_z.find("/conditions/0/strategy"), std::string::npos) << no_z;
  EXPECT_NE(no_z.find("trained with Interaction model " + sha.substr(0, 12) + " with z of 6 numbers"),
            std::string::npos)
      << no_z;
  EXPECT_NE(no_z.find("gives model " + sha.substr(0, 12) + " with z of 0 numbers"), std::string::npos) << no_z;
  EXPECT_NE(Validate("none", with_z).find("gives no model with z of 0 numbers"), std::string::npos);
  // Another model of the same z size is refused by its hash.
  const fs::path other = WritePolicy({6, std::string(64, 'f')});
  EXPECT_NE(Validate("history", other).find("trained with Interaction model ffffffffffff"), std::string::npos);
  // Without z: any Interaction layer.
  const fs::path plain = WritePolicy({});
  EXPECT_EQ(Validate("history", plain), "");
  EXPECT_EQ(Validate("none", plain), "");
}

TEST_F(PolicyZTest, ZIsPartOfThePolicysInputAndOfItsFile) {
  const policy::InteractionInput in{6, std::string(64, 'a')};
  policy::PolicyNetwork net({}, policy::ActionSpace::Paper(), in);
  EXPECT_EQ(net.num_inputs(), policy::kNumFeatures + 6);
  // Weight on z_2 only: the output moves with z_2 and nothing else.
  Eigen::VectorXd p = net.Parameters();
  p.setZero();
  p(3 * (policy::kNumFeatures + 2)) = 1.0;  // W(0, column of z_2), column-major
  net.SetParameters(p);
  Observation o;
  o.height_scan_m.assign(9, 0.0);
  const Conditioning beta = Conditioning::Balanced();
  const StrategyAction a0 = net.Act(policy::Features(o, beta, {0, 0, 0, 0, 0, 0}));
  const StrategyAction a1 = net.Act(policy::Features(o, beta, {0, 0, 1, 0, 0, 0}));
  EXPECT_GT(a1.v_x_mps, a0.v_x_mps);
  EXPECT_EQ(a1.omega_z_radps, a0.omega_z_radps);
  const policy::PolicyNetwork back = policy::PolicyNetwork::FromJson(net.ToJson(), "mem");
  EXPECT_EQ(back.interaction(), in);
  EXPECT_EQ(back.Parameters(), net.Parameters());
  EXPECT_EQ(back.ToJson()["features"].back(), "z_5");
  // A file whose z size disagrees with its feature list is refused.
  nlohmann::json j = net.ToJson();
  j["interaction"]["z_dim"] = 5;
  try {
    policy::PolicyNetwork::FromJson(j, "bad.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: /features: expected the 32 feature names"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tracer
