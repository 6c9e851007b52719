#pragma once
// Friction the nmpc Execution plans with, lowered where its stance feet slip.
//
// The context's friction is a designer-known descriptor; a strip of ice in
// the path is not (patches are hidden properties). A stance foot that
// slides while it is commanded a force f shows that the ground could not
// carry f's tangential share |f_t| / f_n: the estimate drops to `margin`
// times that ratio (never below min_friction), immediately, so the next
// solve plans forces the ground can carry. While no stance foot slides the
// estimate relaxes back to the nominal μ with time constant
// recovery_time_s, so leaving the strip restores the full pyramid.
//
// A foot counts as sliding when its centre has moved more than
// slip_distance_m along the ground since it settled (settle_time_s after
// touchdown: a landing foot still carries swing speed). A displacement, not
// a speed: a foot sphere rolling on the ground moves its centre at the
// shank's rate times its radius without sliding (a centimetre over a
// stance), and state-estimate noise averages out; a foot on ice slides
// several centimetres within a tenth of a second. After a detection the
// reference moves to where the foot is, so a foot that keeps sliding keeps
// lowering the estimate.

#include <array>

#include <Eigen/Core>

#include "plugins/execution/nmpc/srb_dynamics.h"

namespace tracer::nmpc {

struct SlipParams {
  bool enabled = true;
  double slip_distance_m = 0.03;  ///< tangential travel of a stance foot that counts as sliding
  double settle_time_s = 0.04;    ///< stance time before a foot's reference position is taken
  double margin = 0.7;            ///< planned μ after a slip = margin · the commanded |f_t| / f_n
  double min_friction = 0.05;     ///< floor of the planned μ
  double recovery_time_s = 1.5;   ///< time constant of the return to the nominal μ
};

/// One leg at one tick, as the controller measures it.
struct StanceFootSample {
  bool stance = false;
  double time_in_stance_s = 0.0;
  Eigen::Vector3d p_W_foot_m = Eigen::Vector3d::Zero();    ///< foot sphere centre, world
  Eigen::Vector3d f_W_cmd_N = Eigen::Vector3d::Zero();     ///< reaction force it was commanded
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();          ///< ground normal under it
};

class SlipEstimator {
 public:
  explicit SlipEstimator(const SlipParams& params = {}) : params_(params) {}

  /// Starts an episode planning with `nominal_friction`.
  void Reset(double nominal_friction);

  /// One control tick of length dt_s. Returns true when a foot slid.
  bool Update(double dt_s, const std::array<StanceFootSample, kNumLegs>& feet);

  /// The μ to plan with now (≤ the nominal).
  double friction() const { return friction_; }
  double nominal_friction() const { return nominal_; }
  const SlipParams& params() const { return params_; }

 private:
  SlipParams params_;
  double nominal_ = 0.5;
  double friction_ = 0.5;
  std::array<bool, kNumLegs> anchored_{};               ///< reference taken this stance
  std::array<Eigen::Vector3d, kNumLegs> anchor_W_m_{};  ///< foot centre when it settled
};

}  // namespace tracer::nmpc
