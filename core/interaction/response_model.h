#pragma once
// The Interaction layer's model (docs/interaction.md): an encoder E over the
// last K decision intervals, z_t = E(H_t), and a predictor of the response
// the robot will show over the next interval, r̂_t = f(z_t, o_t, Θ_t).
//
// Both are linear in fixed feature maps and are fitted together by ridge
// regression on standardised responses (ResponseDataset, FitResponseModel):
//
//   ŷ = A φ_now(o, Θ) + z + C (z ⊗ θ̃)      (C only for the "bilinear" class)
//   z = E φ_hist(H)                          (6 numbers: the history's
//                                              predicted shift of each
//                                              response component, in σ)
//
// with y = (r − μ_r)/σ_r, σ_r the responses' standard deviations in the
// training data. The no-history baseline is the same predictor with z ≡ 0,
// fitted the same way on φ_now alone.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/layers/messages.h"

namespace tracer {

/// φ_now(o, Θ): what the predictor sees of the present (docs/interaction.md).
std::vector<double> CurrentFeatures(const Observation& o, const StrategyAction& theta);
std::vector<std::string> CurrentFeatureNames();

/// φ_hist(H): means over the last `intervals` (Θ, r) pairs of the history
/// (fewer at the start of an episode), the last response, and the fraction
/// of the K intervals that exist.
std::vector<double> HistoryFeatures(const InteractionHistory& history, int intervals);
std::vector<std::string> HistoryFeatureNames();

/// φ_priv(c): the context's true properties, which no deployed Interaction
/// layer is given — the lowest friction anywhere, the largest compliance
/// (1e3 × m/N) and the payload (ContextFeatures). The `privileged` class
/// encodes these instead of the history: an upper bound on what inferring
/// them from the history could give.
std::vector<double> PrivilegedFeatures(const ContextFeatures& context);
std::vector<std::string> PrivilegedFeatureNames();

/// One linear map with input standardisation: y = W^T [1, (x − μ)/s].
struct StandardisedLinear {
  Eigen::VectorXd mean, scale;  ///< per input
  Eigen::MatrixXd weights;      ///< (1 + inputs) × outputs
  Eigen::VectorXd Apply(const std::vector<double>& x) const;
  Eigen::VectorXd Apply(const Eigen::VectorXd& x) const;
  nlohmann::json ToJson() const;
  static StandardisedLinear FromJson(const nlohmann::json& j, const std::string& file, const std::string& pointer);
};

struct ResponseModel {
  /// "linear", "bilinear", or "privileged" (linear, with the encoder over
  /// φ_priv(c) instead of φ_hist(H))
  std::string model_class = "linear";
  int history_intervals = 5;           ///< K
  double ridge_lambda = 1.0;
  std::array<double, Response::kSize> response_mean{}, response_sigma{};
  StandardisedLinear encoder;          ///< φ_hist → z
  StandardisedLinear predictor;        ///< φ_now → ŷ without z
  /// bilinear: (z ⊗ θ̃) → ŷ, θ̃ = Θ's (v_x, ω_z, h) standardised by
  /// theta_mean/theta_scale; empty for "linear".
  Eigen::MatrixXd coupling;
  Eigen::Vector3d theta_mean = Eigen::Vector3d::Zero(), theta_scale = Eigen::Vector3d::Ones();
  StandardisedLinear baseline;         ///< no history: φ_now → ŷ

  int z_dim() const { return Response::kSize; }
  bool privileged() const { return model_class == "privileged"; }
  /// z = E φ_hist(H); a privileged model has no history encoder (InvariantError).
  std::vector<double> Encode(const InteractionHistory& history) const;
  /// z = E φ_priv, φ_priv = PrivilegedFeatures(c), for a privileged model
  /// only (InvariantError otherwise).
  std::vector<double> EncodePrivileged(const std::vector<double>& privileged_features) const;
  /// r̂ and σ; an empty `z` gives the no-history baseline's prediction.
  ResponsePrediction Predict(const std::vector<double>& z, const Observation& o, const StrategyAction& theta) const;
};

/// The "format" of an interaction model file.
inline constexpr const char* kResponseModelFormat = "tracer-interaction-model-1";
/// Largest history length K a model or fit spec may ask for.
inline constexpr int kMaxHistoryIntervals = 1000;

/// The model file: the model, and provenance (what data, which choices, the
/// validation figures). Errors name the file and the JSON pointer.
struct ResponseModelFile {
  ResponseModel model;
  nlohmann::json provenance = nlohmann::json::object();
  std::string sha256;  ///< of the file's bytes, set by Load
};
ResponseModelFile LoadResponseModel(const std::filesystem::path& file);
/// Written atomically (core/common/output_file.h): the previous file stays
/// whole if writing fails.
void SaveResponseModel(const ResponseModelFile& m, const std::filesystem::path& file);

}  // namespace tracer
