// The Interaction model against data whose answer is known: a response
// linear in the command is recovered exactly by both predictors; a hidden
// per-episode shift of the response is invisible to the no-history baseline
// and recovered from the history; fitting is deterministic; the file round
// trip keeps every prediction; broken files are refused with the JSON path.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/interaction/fit.h"
#include "core/interaction/response_model.h"
#include "core/model/portable_random.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

// Episodes of `steps` decisions with random held commands; every response
// component is a known affine function of Θ plus `shift` × (a hidden
// per-episode value in [−1, 1]).
ResponseDataset Synthetic(int episodes, int steps, double shift, std::uint64_t seed) {
  SplitMix64 rng(seed);
  ResponseDataset d;
  d.experiment = "synthetic";
  d.identity_hash = std::string(64, 'a');
  for (int e = 0; e < episodes; ++e) {
    const double hidden = 2.0 * rng.Uniform01() - 1.0;
    ResponseEpisode ep;
    for (int t = 0; t < steps; ++t) {
      ResponseSampleRow r;
      r.episode_id = e + 1;
      r.step = t;
      r.context = "c" + std::to_string(e);
      r.theta.v_x_mps = 0.05 + 0.4 * rng.Uniform01();
      r.theta.omega_z_radps = 0.4 * rng.Uniform01() - 0.2;
      r.theta.body_height_m = 0.22 + 0.1 * rng.Uniform01();
      r.observation.height_scan_m.assign(9, 0.0);
      const double v = r.theta.v_x_mps, w = r.theta.omega_z_radps, h = r.theta.body_height_m;
      r.response.values = {0.9 * v - 0.01 + 0.05 * shift * hidden,
                           0.8 * w + 0.02 * shift * hidden,
                           h - 0.01 - 0.01 * shift * hidden,
                           0.01 + 0.05 * v + 0.02 * shift * (hidden + 1.0),
                           40.0 + 100.0 * v + 20.0 * shift * hidden,
                           0.002 + 0.002 * shift * (hidden + 1.0)};
      ep.rows.push_back(r);
    }
    d.episodes.push_back(ep);
  }
  return d;
}

TEST(ResponseModelTest, ALinearResponseIsRecoveredByBothPredictors) {
  const ResponseDataset train = Synthetic(20, 30, /*shift=*/0.0, 1);
  const ResponseDataset test = Synthetic(5, 30, 0.0, 2);
  const ResponseModel m = FitResponseModel(train, {"linear", 3, 1e-8});
  const ResponseErrors e = EvaluateResponseModel(m, test);
  EXPECT_LT(e.history, 1e-4);
  EXPECT_LT(e.no_history, 1e-4);
  EXPECT_EQ(e.rows, 150u);
}

TEST(ResponseModelTest, AHiddenShiftIsRecoveredFromTheHistoryOnly) {
  const ResponseDataset train = Synthetic(60, 30, /*shift=*/1.0, 3);
  const ResponseDataset test = Synthetic(10, 30, 1.0, 4);
  for (const char* cls : {"linear", "bilinear"}) {
    const ResponseModel m = FitResponseModel(train, {cls, 5, 1e-6});
    const ResponseErrors e = EvaluateResponseModel(m, test);
    // Without history the shift is unexplained: far above the < 1e-4 of the
    // shift-free data (its size is the shift's share of each σ, ≈ 0.4 here).
    EXPECT_GT(e.no_history, 0.2) << cls;
    // With history only the first interval of each episode is unexplained.
    EXPECT_LT(e.history, 0.25 * e.no_history) << cls << " " << e.history << " vs " << e.no_history;
  }
}

TEST(ResponseModelTest, FittingIsDeterministicAndTheFileKeepsEveryPrediction) {
  const ResponseDataset train = Synthetic(30, 20, 1.0, 5);
  const ResponseModel a = FitResponseModel(train, {"bilinear", 3, 0.1});
  const ResponseModel b = FitResponseModel(train, {"bilinear", 3, 0.1});
  EXPECT_EQ(a.predictor.weights, b.predictor.weights);
  EXPECT_EQ(a.encoder.weights, b.encoder.weights);
  EXPECT_EQ(a.coupling, b.coupling);
  EXPECT_EQ(a.baseline.weights, b.baseline.weights);

  const fs::path file = fs::temp_directory_path() / ("tracer_model_" + std::to_string(::getpid()) + ".json");
  ResponseModelFile f;
  f.model = a;
  f.provenance = {{"note", "test"}};
  SaveResponseModel(f, file);
  const ResponseModelFile back = LoadResponseModel(file);
  EXPECT_EQ(back.sha256.size(), 64u);
  EXPECT_EQ(back.provenance["note"], "test");
  const ResponseDataset test = Synthetic(3, 20, 1.0, 6);
  for (const ResponseEpisode& ep : test.episodes)
    for (std::size_t i = 0; i < ep.rows.size(); ++i) {
      const InteractionHistory h = ep.HistoryAt(i, 3);
      const std::vector<double> z = a.Encode(h);
      EXPECT_EQ(back.model.Encode(h), z);
      const ResponsePrediction p = a.Predict(z, ep.rows[i].observation, ep.rows[i].theta);
      const ResponsePrediction q = back.model.Predict(z, ep.rows[i].observation, ep.rows[i].theta);
      for (int c = 0; c < Response::kSize; ++c) EXPECT_NEAR(q.r_hat[c], p.r_hat[c], 1e-12 * (1 + std::abs(p.r_hat[c])));
    }
  fs::remove(file);
}

std::string LoadError(const std::string& text) {
  const fs::path file = fs::temp_directory_path() / ("tracer_bad_model_" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << text;
  std::string what;
  try {
    LoadResponseModel(file);
  } catch (const InputError& e) {
    what = e.what();
  }
  fs::remove(file);
  return what;
}

// The hidden per-episode value, told to the model as if it were the
// context's payload: the privileged class recovers the shift from its very
// first decision, where the history model has nothing yet.
ResponseDataset WithPrivilegedHidden(ResponseDataset d, double shift) {
  for (ResponseEpisode& e : d.episodes) {
    // Recover the hidden value from the planted slip: 0.01 + 0.05 v + 0.02 s (h + 1).
    const ResponseSampleRow& r0 = e.rows.front();
    const double hidden = (r0.response.values[3] - 0.01 - 0.05 * r0.theta.v_x_mps) / (0.02 * shift) - 1.0;
    for (ResponseSampleRow& r : e.rows) r.privileged = {1.0, 0.0, 10.0 + 5.0 * hidden};
  }
  return d;
}

TEST(ResponseModelTest, ThePrivilegedClassReadsTheHiddenPropertyFromTheContext) {
  const ResponseDataset train = WithPrivilegedHidden(Synthetic(30, 20, 1.0, 11), 1.0);
  const ResponseDataset test = WithPrivilegedHidden(Synthetic(8, 20, 1.0, 12), 1.0);
  const ResponseModel privileged = FitResponseModel(train, {"privileged", 1, 1e-8});
  ASSERT_TRUE(privileged.privileged());
  const ResponseErrors e = EvaluateResponseModel(privileged, test);
  EXPECT_LT(e.history, 1e-4);       // the planted response is affine in Θ and the property
  EXPECT_GT(e.no_history, 0.1);     // without it, the shift is noise
  const ResponseSampleRow& first = test.episodes[0].rows[0];
  const ResponsePrediction p = privileged.Predict(privileged.EncodePrivileged(first.privileged), first.observation, first.theta);
  for (int c = 0; c < Response::kSize; ++c) EXPECT_NEAR(p.r_hat[c], first.response.values[c], 1e-4) << c;
  EXPECT_THROW(privileged.Encode(InteractionHistory{}), InvariantError);
  // A fixed scale: σ_r and μ_r taken from another model, predictions unchanged.
  const ResponseModel other = FitResponseModel(Synthetic(10, 10, 0.3, 5), {"linear", 2, 1.0});
  const ResponseModel scaled = FitResponseModel(train, {"privileged", 1, 1e-8}, &other);
  EXPECT_EQ(scaled.response_sigma, other.response_sigma);
  const ResponsePrediction q = scaled.Predict(scaled.EncodePrivileged(first.privileged), first.observation, first.theta);
  for (int c = 0; c < Response::kSize; ++c) EXPECT_NEAR(q.r_hat[c], p.r_hat[c], 1e-4) << c;
  // File round trip; the class and its feature names are checked on load.
  ResponseModelFile f;
  f.model = privileged;
  const fs::path file = fs::temp_directory_path() / ("tracer_privileged_" + std::to_string(::getpid()) + ".json");
  SaveResponseModel(f, file);
  const ResponseModelFile back = LoadResponseModel(file);
  EXPECT_TRUE(back.model.privileged());
  EXPECT_EQ(back.model.EncodePrivileged(first.privileged), privileged.EncodePrivileged(first.privileged));
  std::ifstream in(file);
  nlohmann::json j = nlohmann::json::parse(in);
  fs::remove(file);
  j["privileged_features"][0] = "friction";
  EXPECT_NE(LoadError(j.dump()).find("/privileged_features: expected the feature names of this build"), std::string::npos)
      << LoadError(j.dump());
}

TEST(ResponseModelTest, BrokenModelFilesAreRefusedWithTheJsonPath) {
  EXPECT_NE(LoadError("not json").find("not JSON"), std::string::npos);
  EXPECT_NE(LoadError("{\"format\": \"other\"}").find("/format: expected \"tracer-interaction-model-1\""),
            std::string::npos);
  // A valid file with one number broken.
  ResponseModelFile f;
  f.model = FitResponseModel(Synthetic(10, 10, 1.0, 7), {"linear", 2, 1.0});
  const fs::path file = fs::temp_directory_path() / ("tracer_model_ok_" + std::to_string(::getpid()) + ".json");
  SaveResponseModel(f, file);
  std::ifstream in(file);
  nlohmann::json j = nlohmann::json::parse(in);
  fs::remove(file);
  j["response_sigma"][4] = -1.0;
  EXPECT_NE(LoadError(j.dump()).find("/response_sigma/4: expected a scale in [1e-12, 1e12], found -1"), std::string::npos)
      << LoadError(j.dump());
  j["response_sigma"][4] = 1.0;
  j["history_intervals"] = 0;
  EXPECT_NE(LoadError(j.dump()).find("/history_intervals: expected an integer in [1, 1000]"), std::string::npos)
      << LoadError(j.dump());
  j["history_intervals"] = 2;
  j["encoder"]["weights"].erase(0);
  EXPECT_NE(LoadError(j.dump()).find("/encoder/weights: expected an array of 20 rows"), std::string::npos);
}

std::string FitSpecError(const std::string& text) {
  const fs::path file = fs::temp_directory_path() / ("tracer_fit_spec_" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << text;
  std::string what;
  try {
    FitInteraction(LoadInteractionFitSpec(file));
  } catch (const InputError& e) {
    what = e.what();
  }
  fs::remove(file);
  return what;
}

TEST(InteractionFitSpecTest, BadSpecsAreRefusedWithTheJsonPath) {
  const std::string base = R"("name": "x", "train_db": "no_such_train.sqlite", "validation_db": "v.sqlite", "output": "m.json")";
  EXPECT_NE(FitSpecError("{" + base + R"(, "extra": 1})").find("/extra: expected one of name"), std::string::npos);
  EXPECT_NE(FitSpecError("{" + base + R"(, "candidates": {"ridge_lambda": [-1]}})")
                .find("/candidates/ridge_lambda/0: expected a finite positive number, found -1"),
            std::string::npos);
  EXPECT_NE(FitSpecError("{" + base + R"(, "candidates": {"model_class": ["mlp"]}})")
                .find("/candidates/model_class/0: expected \"linear\", \"bilinear\" or \"privileged\""),
            std::string::npos);
  EXPECT_NE(FitSpecError(R"({"name": "x"})").find("/train_db: expected a path"), std::string::npos);
  const std::string missing = FitSpecError("{" + base + "}");
  EXPECT_NE(missing.find("tracer_fit_spec_"), std::string::npos) << missing;  // the spec file
  EXPECT_NE(missing.find("/train_db: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("no such file"), std::string::npos) << missing;
}

}  // namespace
}  // namespace tracer
