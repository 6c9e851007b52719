// The heterogeneous study's splits (experiments/hetero, docs/study_protocol.md)
// keep their promise: training, validation and test share no terrain seed, no
// patch layout and no context, none of them reuses a seed of the Perlin study
// or of the capability sweep, each covers every terrain family (classified by
// the same rule the reports use), and test.json is the study: at least nine
// contexts under the five conditions of Table I.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <utility>

#include "analysis/common/context_spec.h"
#include "core/experiment/spec.h"
#include "core/plugin/registry.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
const fs::path kExperiments = fs::path(TRACER_SOURCE_DIR) / "experiments";
const std::set<std::string> kFamilies = {"perlin", "slope",      "stairs",  "blocks",
                                         "friction", "compliance", "payload", "patches"};

class StudySplitsTest : public ::testing::Test {
 protected:
  ExperimentSpec Load(const std::string& file, SpecKind kind = SpecKind::kExperiment) {
    return LoadSpec(kExperiments / file, {}, registry_, kind);
  }
  PluginRegistry registry_{{fs::path(TRACER_PLUGIN_DIR)}};
};

std::set<std::int64_t> Seeds(const ExperimentSpec& s) {
  std::set<std::int64_t> out;
  for (const ContextSpec& c : s.contexts) out.insert(c.terrain.terrain.seed);
  return out;
}

std::set<std::pair<double, double>> PatchLayouts(const ExperimentSpec& s) {
  std::set<std::pair<double, double>> out;
  for (const ContextSpec& c : s.contexts)
    for (const GroundPatch& p : c.terrain.patches) out.insert({p.x_from_m, p.x_to_m});
  return out;
}

std::set<std::string> Families(const ExperimentSpec& s) {
  std::set<std::string> out;
  for (const ContextSpec& c : s.contexts) {
    const analysis::ContextDifficulty d = analysis::DeriveDifficulty(c.terrain);
    EXPECT_TRUE(kFamilies.count(d.family)) << s.name << "/" << c.name << ": family " << d.family << " " << d.note;
    out.insert(d.family);
  }
  return out;
}

template <class T>
std::set<T> Common(const std::set<T>& a, const std::set<T>& b) {
  std::set<T> out;
  for (const T& x : a)
    if (b.count(x)) out.insert(x);
  return out;
}

TEST_F(StudySplitsTest, SplitsAreDisjointAndEachCoversEveryFamily) {
  const std::map<std::string, ExperimentSpec> splits = {
      {"train", Load("hetero/train.json", SpecKind::kTraining)},
      {"validation", Load("hetero/validation.json")},
      {"test", Load("hetero/test.json")},
      {"wide train", Load("hetero/wide/train.json", SpecKind::kTraining)},
      {"wide validation", Load("hetero/wide/validation.json")},
      {"wide test", Load("hetero/wide/test.json")},
      // The sampled calibration's splits: contexts drawn by generators from
      // three seeds, expanded on load.
      {"sampled train", Load("calibration/sampled/sweep_train.json")},
      {"sampled validation", Load("calibration/sampled/sweep_validation.json")},
      {"sampled test", Load("calibration/sampled/sweep_test.json")}};
  for (const auto& [name, s] : splits) EXPECT_EQ(Families(s), kFamilies) << name;
  EXPECT_EQ(splits.at("sampled train").contexts.size(), 96u);
  EXPECT_EQ(splits.at("sampled validation").contexts.size(), 32u);
  for (auto a = splits.begin(); a != splits.end(); ++a)
    for (auto b = std::next(a); b != splits.end(); ++b) {
      EXPECT_TRUE(Common(Seeds(a->second), Seeds(b->second)).empty()) << a->first << " and " << b->first
                                                                        << " share a terrain seed";
      EXPECT_TRUE(Common(PatchLayouts(a->second), PatchLayouts(b->second)).empty())
          << a->first << " and " << b->first << " share a patch strip";
      std::set<std::string> terrains_a, terrains_b;
      for (const ContextSpec& c : a->second.contexts) {
        nlohmann::json j = c.json;
        j.erase("name");
        terrains_a.insert(j.dump());
      }
      for (const ContextSpec& c : b->second.contexts) {
        nlohmann::json j = c.json;
        j.erase("name");
        terrains_b.insert(j.dump());
      }
      EXPECT_TRUE(Common(terrains_a, terrains_b).empty()) << a->first << " and " << b->first << " share a context";
    }
  // Nor do they reuse the Perlin study's seeds, the capability sweep's or
  // the Execution tuning set's.
  for (const char* other :
       {"table1.json", "hetero/capability.json", "hetero/capability_fresh.json", "hetero/execution_tuning.json"})
    for (const auto& [name, s] : splits)
      EXPECT_TRUE(Common(Seeds(s), Seeds(Load(other))).empty()) << name << " shares a seed with " << other;
  EXPECT_TRUE(Common(Seeds(splits.at("test")), Seeds(Load("train_hl.json", SpecKind::kTraining))).empty());
}

// The widened benchmark lies just inside the terrain-aware Execution's
// envelope (docs/heterogeneous.md, "The widened benchmark"): every context's
// difficulty is inside the levels the capability sweep walks, and above the
// previous splits' range in the families where the envelope grew.
TEST_F(StudySplitsTest, WidenedSplitsLieInsideTheMeasuredEnvelope) {
  for (const char* file : {"hetero/wide/train.json", "hetero/wide/validation.json", "hetero/wide/test.json"}) {
    const ExperimentSpec s = Load(file, std::string(file).find("train") != std::string::npos ? SpecKind::kTraining
                                                                                            : SpecKind::kExperiment);
    bool beyond_previous = false;
    for (const ContextSpec& c : s.contexts) {
      SCOPED_TRACE(std::string(file) + "/" + c.name);
      const nlohmann::json& t = c.json.at("terrain");
      const std::string type = t.at("type");
      if (type == "perlin") {
        EXPECT_LE(t.at("amplitude_m").get<double>(), 0.2);
      }
      if (type == "slope") {
        EXPECT_LE(std::abs(t.at("slope_rad").get<double>()), 0.35);
      }
      if (type == "stairs") {
        EXPECT_LE(std::abs(t.at("step_height_m").get<double>()), 0.12);
        beyond_previous |= std::abs(t.at("step_height_m").get<double>()) > 0.05;
      }
      if (type == "blocks") {
        EXPECT_LE(t.at("block_height_m").get<double>(), 0.09);
      }
      if (c.json.contains("friction")) {
        EXPECT_GE(c.json.at("friction").get<double>(), 0.15);
      }
      if (c.json.contains("payload_kg")) {
        EXPECT_LE(c.json.at("payload_kg").get<double>(), 25.0);
      }
      if (c.json.contains("contact_stiffness_Npm")) {
        EXPECT_GE(c.json.at("contact_stiffness_Npm").get<double>(), 1000.0);
      }
      if (c.json.contains("patches"))
        for (const nlohmann::json& p : c.json.at("patches")) {
          if (p.contains("friction")) {
            EXPECT_GE(p.at("friction").get<double>(), 0.12);
          }
          if (p.contains("contact_stiffness_Npm")) {
            EXPECT_GE(p.at("contact_stiffness_Npm").get<double>(), 1000.0);
          }
        }
    }
    EXPECT_TRUE(beyond_previous) << file << ": stairs beyond the previous splits' 0.05 m";
  }
}

// The conditions of Table I (names, objective parameters, Strategy
// plugins) over the heterogeneous contexts, and validation runs exactly the
// files test runs (by content): what was chosen on one is what the other
// reports.
TEST_F(StudySplitsTest, TestSplitIsTheHeterogeneousStudyUnderTheConditionsOfTableOne) {
  const ExperimentSpec test = Load("hetero/test.json");
  const ExperimentSpec validation = Load("hetero/validation.json");
  const ExperimentSpec table1 = Load("table1.json");
  EXPECT_GE(test.contexts.size(), 9u);
  // Table I's five roles (its steered baselines belong to the Perlin study).
  std::size_t with_role = 0;
  for (const ConditionSpec& t1 : table1.conditions) {
    if (t1.role == Role::kNone) continue;
    ASSERT_LT(with_role, test.conditions.size());
    const ConditionSpec& t = test.conditions[with_role++];
    EXPECT_EQ(t.name, t1.name);
    EXPECT_EQ(t.role, t1.role) << t.name;
    EXPECT_EQ(t.objective.params, t1.objective.params) << t.name;
    EXPECT_EQ(t.strategy.plugin, t1.strategy.plugin) << t.name;
  }
  EXPECT_EQ(with_role, 5u);
  EXPECT_EQ(test.conditions.size(), with_role);
  auto files = [](const ExperimentSpec& spec) {
    std::map<std::string, std::string> f;
    for (const InputFile& file : spec.input_files)
      if (file.pointer.rfind("/conditions", 0) == 0) f[file.pointer] = file.sha256;
    return f;
  };
  EXPECT_FALSE(files(test).empty());
  EXPECT_EQ(files(test), files(validation));
}

// The calibration data and study run exactly the contexts of the split they
// belong to (their perturbation blocks aside: how a study repeats a context
// is its own choice), with the shipped heterogeneous policy and Interaction
// model.
TEST_F(StudySplitsTest, CalibrationSpecsRunTheirSplitsContextsAndTheShippedPolicy) {
  auto contexts = [](const ExperimentSpec& s) {
    std::vector<std::string> out;
    for (const ContextSpec& c : s.contexts) {
      nlohmann::json j = c.json;
      j.erase("perturbation");
      out.push_back(j.dump());
    }
    return out;
  };
  auto policy_files = [](const ExperimentSpec& s) {
    std::set<std::string> f;
    for (const InputFile& file : s.input_files)
      if (file.pointer.find("/strategy/") != std::string::npos || file.pointer.find("/interaction/") != std::string::npos)
        f.insert(file.sha256);
    return f;
  };
  const ExperimentSpec test = Load("hetero/test.json");
  // The heterogeneous study's files but its Fixed command: the policy and
  // the Interaction model.
  std::set<std::string> shipped = policy_files(test);
  for (const InputFile& file : test.input_files)
    if (file.path.filename() == "go2_hetero_fixed.json") shipped.erase(file.sha256);
  ASSERT_EQ(shipped.size(), 2u);
  const std::map<std::string, std::vector<std::string>> split = {
      {"train", contexts(Load("hetero/train.json", SpecKind::kTraining))},
      {"validation", contexts(Load("hetero/validation.json"))},
      {"test", contexts(test)}};
  for (const auto& [name, want] : split) {
    const ExperimentSpec sweep = Load("calibration/sweep_" + name + ".json");
    EXPECT_EQ(contexts(sweep), want) << name;
    EXPECT_EQ(sweep.conditions.size(), 25u) << name;
    EXPECT_EQ(policy_files(sweep), shipped) << name;
  }
  EXPECT_EQ(contexts(Load("calibration/validation.json")), split.at("validation"));
  EXPECT_EQ(contexts(Load("calibration.json")), split.at("test"));
  EXPECT_EQ(policy_files(Load("calibration.json")), shipped);
  EXPECT_EQ(policy_files(Load("calibration/validation.json")), shipped);
}

// The replicated studies of the heterogeneous contexts repeat them with the
// one perturbation block of experiments/hetero/perturbation.json (the seeds
// study passes that file with --set); the calibration study keeps each
// context's own terrain, as its oracle sweep does.
TEST_F(StudySplitsTest, ReplicatedStudiesUseTheSharedPerturbationBlock) {
  std::ifstream in(fs::path(TRACER_SOURCE_DIR) / "experiments/hetero/perturbation.json");
  const nlohmann::json shared = nlohmann::json::parse(in);
  nlohmann::json fixed_terrain = shared;
  fixed_terrain["redraw_terrain"] = false;
  const std::vector<std::pair<std::string, nlohmann::json>> studies = {
      {"hetero/test.json", shared}, {"interaction_eval.json", shared}, {"calibration.json", fixed_terrain}};
  for (const auto& [file, want] : studies) {
    const ExperimentSpec s = Load(file);
    EXPECT_GE(s.repeats, 3) << file;
    for (const ContextSpec& c : s.contexts) {
      ASSERT_TRUE(c.json.contains("perturbation")) << file << " " << c.name;
      EXPECT_EQ(c.json.at("perturbation"), want) << file << " " << c.name;
    }
  }
}

}  // namespace
}  // namespace tracer
