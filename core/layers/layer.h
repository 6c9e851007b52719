#pragma once
// Base of the four layer interfaces. Public methods are non-virtual and call
// private Do* virtuals (NVI) so the core can validate, time and tag every
// plugin call in one place. Call order for every layer:
//   VisitParams(reader)  -> parameters set from the spec
//   Configure(config)    -> once per run, after parameters are set
//   Reset(episode)       -> once per episode, before the first per-step call
//   per-step call        -> Select / Infer / Act / Control

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/common/constants.h"
#include "core/common/param.h"
#include "core/layers/messages.h"
#include "core/layers/theta.h"

namespace tracer {

class RobotModel;  // core/model/robot_model.h
class TerrainMap;  // core/model/terrain.h

/// The four roles of the hierarchy.
enum class LayerKind : std::uint32_t { kObjective = 1, kInteraction = 2, kStrategy = 3, kExecution = 4 };
const char* ToString(LayerKind k);

/// What a layer learns once per run.
struct LayerConfig {
  const RobotModel* robot = nullptr;  ///< never null when called by the runner
  double dt_sim_s = kDefaultDtSim_s;            ///< physics step
  double dt_decision_s = kDefaultDtDecision_s;  ///< Strategy decision interval (paper: 0.2 s)
  std::filesystem::path spec_dir;     ///< folder of the spec, for relative file params
  /// True when `tracer train` builds the layer: a trainable Strategy then
  /// gets its network from the trainer instead of its `file` parameter.
  bool training = false;

  /// A file parameter's path: as given when absolute, else relative to the
  /// spec's folder (how every plugin's `file` parameter is meant).
  std::filesystem::path ResolveFile(const std::string& file) const {
    const std::filesystem::path p(file);
    return p.is_absolute() ? p : spec_dir / p;
  }
};

/// What a layer learns at the start of every episode.
struct EpisodeSetup {
  const TerrainMap* terrain = nullptr;  ///< same height data the physics uses
  ContextFeatures context;
  Task task;
  std::uint64_t seed = 0;               ///< per-episode seed for any randomness
};

/// A named number a layer records for the decision in progress (stored in
/// `decision_signal`, docs/writing_a_plugin.md "Signals").
struct LayerSignal {
  std::string name;
  double value = 0.0;
};

/// Distinct signal names one layer may emit in one decision.
inline constexpr std::size_t kMaxSignalsPerDecision = 64;

class Layer {
 public:
  virtual ~Layer() = default;
  Layer() = default;
  Layer(const Layer&) = delete;
  Layer& operator=(const Layer&) = delete;

  virtual LayerKind kind() const = 0;

  /// Walks every tunable of the plugin (see core/common/param.h).
  void VisitParams(ParamVisitor& v) { DoVisitParams(v); }
  void Configure(const LayerConfig& config);
  void Reset(const EpisodeSetup& episode);

  /// The signals emitted since the last call, one per name (the last value
  /// emitted), in the order first emitted; clears them. The episode loop
  /// calls it once per decision, after the decision's physics.
  std::vector<LayerSignal> TakeSignals();

 protected:
  /// Records `value` under `name` for the decision in progress. Names are
  /// 1–64 characters of [a-z0-9_]; values finite; at most
  /// kMaxSignalsPerDecision distinct names per decision (InvariantError,
  /// which fails the episode naming the layer, otherwise).
  void EmitSignal(const std::string& name, double value);

 private:
  std::vector<LayerSignal> signals_;

  virtual void DoVisitParams(ParamVisitor& v) { (void)v; }
  virtual void DoConfigure(const LayerConfig& config) { (void)config; }
  virtual void DoReset(const EpisodeSetup& episode) { (void)episode; }
};

/// Objective: (g, η, c) -> β.
class ObjectiveLayer : public Layer {
 public:
  static constexpr LayerKind kKind = LayerKind::kObjective;
  LayerKind kind() const final { return kKind; }
  Conditioning Select(const Task& g, const Preference& eta, const ContextFeatures& c);

 private:
  virtual Conditioning DoSelect(const Task& g, const Preference& eta, const ContextFeatures& c) = 0;
};

/// Interaction: H_t = (o_{t-K:t}, Θ_{t-K:t-1}, r_{t-K:t-1}) -> z_int, and
/// optionally the response r̂ the robot should show over the next interval
/// under Θ_t (paper III-B: the prediction error is the adaptation signal).
class InteractionLayer : public Layer {
 public:
  static constexpr LayerKind kKind = LayerKind::kInteraction;
  LayerKind kind() const final { return kKind; }
  InteractionLatent Infer(const InteractionHistory& history);
  /// r̂_t from z_t, o_t and the Θ_t the Strategy chose; none when the layer
  /// does not predict. Throws InvariantError on a non-finite or
  /// non-positive σ.
  std::optional<ResponsePrediction> Predict(const InteractionLatent& z, const Observation& o,
                                            const StrategyAction& theta);
  /// How many past decisions the runner should keep in the history (K).
  int HistoryLength() const { return DoHistoryLength(); }

 private:
  virtual InteractionLatent DoInfer(const InteractionHistory& history) = 0;
  virtual std::optional<ResponsePrediction> DoPredict(const InteractionLatent& z, const Observation& o,
                                                      const StrategyAction& theta) {
    (void)z, (void)o, (void)theta;
    return std::nullopt;
  }
  virtual int DoHistoryLength() const { return 0; }
};

/// Strategy: (o, g, β, z_int) -> Θ. Throws InvariantError on a non-finite Θ.
class StrategyLayer : public Layer {
 public:
  static constexpr LayerKind kKind = LayerKind::kStrategy;
  LayerKind kind() const final { return kKind; }
  StrategyAction Act(const Observation& o, const Task& g, const Conditioning& beta,
                     const InteractionLatent& z);
  /// Why this (configured) Strategy cannot take the z of an Interaction
  /// layer — e.g. a policy trained with another Interaction model — or ""
  /// (the spec validator asks with the z of an empty history).
  std::string InteractionProblem(const InteractionLatent& z) const { return DoInteractionProblem(z); }
  /// The bounds this (configured) Strategy commands components of Θ within
  /// — a policy's action space, a constant's values — in the order of
  /// kThetaComponents; empty when it cannot say. The spec validator checks
  /// them against the range every Execution accepts (core/layers/theta.h);
  /// the store keeps them with the condition, and analysis normalises Θ by
  /// them instead of assuming an action space.
  std::vector<ThetaBound> ThetaBounds() const { return DoThetaBounds(); }

 private:
  virtual std::vector<ThetaBound> DoThetaBounds() const { return {}; }
  virtual std::string DoInteractionProblem(const InteractionLatent& z) const {
    (void)z;
    return "";
  }
  virtual StrategyAction DoAct(const Observation& o, const Task& g, const Conditioning& beta,
                               const InteractionLatent& z) = 0;
};

/// Execution: (x, Θ) -> u, called every physics step. Throws InvariantError on
/// torques of the wrong size or non-finite torques.
class ExecutionLayer : public Layer {
 public:
  static constexpr LayerKind kKind = LayerKind::kExecution;
  LayerKind kind() const final { return kKind; }
  JointTorques Control(const RobotState& x, const StrategyAction& theta);
  /// Solves made since the last call (moved out; the runner records them).
  std::vector<SolveRecord> TakeSolveRecords() { return DoTakeSolveRecords(); }

 private:
  virtual JointTorques DoControl(const RobotState& x, const StrategyAction& theta) = 0;
  virtual std::vector<SolveRecord> DoTakeSolveRecords() { return {}; }
};

}  // namespace tracer
