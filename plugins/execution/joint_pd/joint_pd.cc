// Execution plugin `joint_pd`: holds the robot model's home posture with a
// joint-space PD law, τ = Kp (q_home − q) − Kd q̇. It does not walk; it is
// the simplest real Execution layer, used by tests, smoke runs and the
// simulator benchmark, and the baseline every controller must beat.

#include "core/model/robot_model.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class JointPdExecution final : public ExecutionLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.Visit({"kp_Nmprad", "N*m/rad", "joint stiffness", 0.0, 1000.0}, kp_);
    v.Visit({"kd_Nmsprad", "N*m*s/rad", "joint damping", 0.0, 100.0}, kd_);
  }
  void DoConfigure(const LayerConfig& config) override { q_home_ = config.robot->home_q_rad(); }
  JointTorques DoControl(const RobotState& x, const StrategyAction&) override {
    return JointTorques{kp_ * (q_home_ - x.q_rad) - kd_ * x.qd_radps};
  }

  double kp_ = 60.0;
  double kd_ = 2.0;
  Eigen::VectorXd q_home_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::JointPdExecution, "joint_pd", "1.0.0")
