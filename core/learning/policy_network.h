#pragma once
// The β-conditioned high-level policy π_HL(o, g, β, z) as data: a small MLP
// with observation normalisation and a squashed, bounded output. The policy
// file (JSON, format "tracer-policy-v1") holds weights, normalisation,
// action bounds and provenance metadata. Shared by the `policy` Strategy
// plugin and by `tracer train`.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/layers/messages.h"
#include "core/layers/theta.h"

namespace tracer::policy {

/// Feature vector of the policy, in this order (kFeatureNames):
/// goal_B x, y (m); goal distance (m); v_B x, y, z (m/s); w_B x, y, z
/// (rad/s); roll, pitch (rad); base height above terrain (m); 9 terrain
/// height-scan values (m, relative to the terrain under the base); previous
/// Θ v_x, ω_z, h_body; β motion, stability, energy. 27 values.
/// A policy trained with an Interaction layer reads its z after these
/// (z_0 … z_{n−1}).
inline constexpr int kNumFeatures = 27;
const std::vector<std::string>& FeatureNames();
Eigen::VectorXd Features(const Observation& o, const Conditioning& beta);
/// Features(o, β) followed by z.
Eigen::VectorXd Features(const Observation& o, const Conditioning& beta, const std::vector<double>& z);

/// The Interaction model a policy was trained with: its z is part of the
/// policy's input, and another model's z (or none) is refused.
struct InteractionInput {
  int z_dim = 0;              ///< 0: the policy reads no z
  std::string model_sha256;   ///< of the Interaction model file ("" when z_dim is 0)
  bool operator==(const InteractionInput&) const = default;
};

/// Why `z` cannot feed a policy trained with `input` ("" when it can). A
/// policy without z accepts any z (it never reads it).
std::string InteractionMismatch(const InteractionInput& input, const InteractionLatent& z);

/// One component of Θ a policy outputs: a StrategyAction field by name, and
/// the interval the squashed output spans.
struct ActionComponent {
  std::string name;  ///< a component of Θ (kThetaComponents)
  double lower = 0.0, upper = 1.0;
  bool operator==(const ActionComponent&) const = default;
};

/// The residual form of an action space: the network outputs a bounded
/// correction around a steered nominal command,
///   Θ_i = clip(n_i + tanh(y_i) · w_i, lower_i, upper_i),
/// with n_i the nominal's component i, except ω_z's:
///   n_ω = clip(k · bearing, ±ω_max) + nominal_ω,
/// the heading term of the `steered` Strategy (bearing = atan2 of the goal in
/// the body frame, the first two features). With zero weights the policy IS
/// that steered command, so training starts from the baseline it has to beat
/// and no weight can make it stand still when lower(v_x) > 0.
struct ResidualForm {
  std::vector<double> nominal;     ///< one per component (ω_z's: an offset to the heading term)
  std::vector<double> half_width;  ///< w_i ≥ 0, one per component (0: the nominal alone)
  double heading_gain_per_s = 1.0;
  double max_yaw_rate_radps = 0.5;
  bool operator==(const ResidualForm&) const = default;
};

/// What a policy outputs: Θ_i = lower_i + (tanh(y_i) + 1)/2 · (upper_i − lower_i)
/// for each component (or the residual form above), so every output lies
/// inside its bounds. Components not output are left unset in the
/// StrategyAction: the Execution holds its nominal. docs/training.md
/// ("Action spaces") gives the bounds and the measurements behind them.
struct ActionSpace {
  std::vector<ActionComponent> components;
  std::optional<ResidualForm> residual;  ///< absent: the absolute form

  /// The paper's 3-D action [v_x, ω_z, h_body] (the Table I study).
  static ActionSpace Paper();
  /// The 6-D action with gait authority: Paper() + swing apex, gait period,
  /// duty factor.
  static ActionSpace Gait();
  /// The 6-D residual action around `nominal` (v_x, h_body and the three gait
  /// components read from it, ω_z steered): bounds of Gait() with v_x ≥ 0.1
  /// m/s, half widths kResidualHalfWidths but ω_z's, which is
  /// `yaw_half_width_radps` (0: ω_z is the heading term alone). Throws
  /// InputError naming `source` when a component is unset.
  static ActionSpace ResidualAround(const StrategyAction& nominal, const std::string& source,
                                    double yaw_half_width_radps = 0.15);
  /// "paper" or "gait"; throws InputError otherwise ("residual" needs its
  /// nominal: ResidualAround).
  static ActionSpace Named(const std::string& name);
  /// "" when the components are valid (components of Θ in the order of
  /// kThetaComponents, each at most once, the first three present, lower <
  /// upper, finite, inside the range every Execution accepts), else why.
  std::string Violation() const;

  int size() const { return static_cast<int>(components.size()); }
  std::vector<std::string> names() const;
  bool operator==(const ActionSpace&) const = default;
};

/// The value of the component `name` of Θ, empty when that optional
/// component is unset.
std::optional<double> ActionValue(const StrategyAction& a, const std::string& name);

/// Names of the action spaces a training spec may ask for (`training.action`).
inline const std::vector<std::string> kActionSpaceNames = {"paper", "gait", "residual"};

/// The residual action's half widths w_i, in Gait() order: v_x 0.15 m/s,
/// ω_z 0.15 rad/s, h_body 0.03 m, swing apex 0.04 m, period 0.1 s, duty
/// 0.07 (docs/training.md, "Residual action").
inline constexpr double kResidualHalfWidths[] = {0.15, 0.15, 0.03, 0.04, 0.10, 0.07};

/// The "format" of a policy file.
inline constexpr const char* kPolicyFormat = "tracer-policy-v1";

class PolicyNetwork {
 public:
  /// Random-free construction: all weights zero (Θ = middle of the bounds).
  PolicyNetwork(std::vector<int> hidden, ActionSpace action, InteractionInput interaction = {});

  /// Parses a policy file; throws InputError naming the file, the JSON path,
  /// expected and found (wrong format tag, shapes, non-finite numbers, ...).
  static PolicyNetwork FromFile(const std::filesystem::path& file);
  static PolicyNetwork FromJson(const nlohmann::json& j, const std::string& file);
  nlohmann::json ToJson() const;

  /// Θ for the feature vector. Deterministic, allocation-light.
  StrategyAction Act(const Eigen::VectorXd& features) const;

  /// The feature vector this network reads for (o, β, z): Features(o, β),
  /// followed by z when the network reads z. Throws InputError naming the
  /// mismatch when z is not the z of the Interaction model it was trained with.
  Eigen::VectorXd FeaturesFor(const Observation& o, const Conditioning& beta, const InteractionLatent& z) const;

  /// The bounds of each component of Θ it outputs (its action space).
  std::vector<ThetaBound> ThetaBounds() const;

  /// Length of the feature vector the network reads.
  int num_inputs() const { return sizes_.front(); }

  /// All trainable numbers (weights then biases, layer by layer).
  int num_parameters() const;
  Eigen::VectorXd Parameters() const;
  void SetParameters(const Eigen::VectorXd& theta);

  Eigen::VectorXd& obs_mean() { return obs_mean_; }
  Eigen::VectorXd& obs_std() { return obs_std_; }
  const ActionSpace& action_space() const { return action_; }
  const InteractionInput& interaction() const { return interaction_; }
  nlohmann::json& metadata() { return metadata_; }
  const nlohmann::json& metadata() const { return metadata_; }

 private:
  std::vector<int> sizes_;  ///< layer widths, inputs first, one output per action component last
  std::vector<Eigen::MatrixXd> W_;
  std::vector<Eigen::VectorXd> b_;
  Eigen::VectorXd obs_mean_, obs_std_;
  ActionSpace action_;
  InteractionInput interaction_;
  nlohmann::json metadata_ = nlohmann::json::object();
};

}  // namespace tracer::policy
