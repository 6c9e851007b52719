// Execution plugin `fault_execution`: an injected Execution fault, for
// validating the interventional diagnosis (docs/analysis.md). It is the
// `nmpc` Execution with every one of its parameters (so a low re-solve rate,
// `mpc_rate_hz`, degrades it as well), whose joint torques reach the robot
// scaled by `torque_scale`: weak actuation, the commanded Θ is tracked badly
// whatever the layers above ask for.

#include "core/plugin/plugin_abi.h"
#include "plugins/execution/nmpc/nmpc_controller.h"

namespace tracer::plugins {

class FaultExecution final : public ExecutionLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    nmpc_.VisitParams(v);
    v.Visit({.name = "torque_scale", .unit = "1",
             .description = "fraction of the NMPC's joint torques that reaches the robot (1 = the nmpc Execution)",
             .min = 0.0, .max = 1.0},
            torque_scale_);
  }
  void DoConfigure(const LayerConfig& config) override { nmpc_.Configure(config); }
  void DoReset(const EpisodeSetup& episode) override { nmpc_.Reset(episode); }
  JointTorques DoControl(const RobotState& x, const StrategyAction& theta) override {
    JointTorques u = nmpc_.Control(x, theta);
    u.tau_Nm *= torque_scale_;
    for (const LayerSignal& s : nmpc_.TakeSignals()) EmitSignal(s.name, s.value);
    return u;
  }
  std::vector<SolveRecord> DoTakeSolveRecords() override { return nmpc_.TakeSolveRecords(); }

  nmpc::NmpcController nmpc_;
  double torque_scale_ = 0.5;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::FaultExecution, "fault_execution", "1.0.0")
