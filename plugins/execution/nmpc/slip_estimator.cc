#include "plugins/execution/nmpc/slip_estimator.h"

#include <algorithm>
#include <cmath>

namespace tracer::nmpc {

void SlipEstimator::Reset(double nominal_friction) {
  nominal_ = nominal_friction;
  friction_ = nominal_friction;
  anchored_.fill(false);
}

bool SlipEstimator::Update(double dt_s, const std::array<StanceFootSample, kNumLegs>& feet) {
  if (!params_.enabled) return false;
  bool slid = false;
  double lowest = friction_;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const StanceFootSample& f = feet[leg];
    if (!f.stance || f.time_in_stance_s < params_.settle_time_s) {
      anchored_[leg] = false;
      continue;
    }
    if (!anchored_[leg]) {
      anchored_[leg] = true;
      anchor_W_m_[leg] = f.p_W_foot_m;
      continue;
    }
    // Travel in the ground's tangent plane since the reference.
    const Eigen::Vector3d d = f.p_W_foot_m - anchor_W_m_[leg];
    if ((d - d.dot(f.n_W) * f.n_W).norm() <= params_.slip_distance_m) continue;
    anchor_W_m_[leg] = f.p_W_foot_m;
    const double fn = f.f_W_cmd_N.dot(f.n_W);
    if (fn <= 0.0) continue;
    const double ratio = (f.f_W_cmd_N - fn * f.n_W).norm() / fn;
    slid = true;
    lowest = std::min(lowest, std::max(params_.min_friction, params_.margin * ratio));
  }
  if (slid) {
    friction_ = lowest;
  } else if (params_.recovery_time_s > 0.0) {
    friction_ += (nominal_ - friction_) * std::min(1.0, dt_s / params_.recovery_time_s);
  } else {
    friction_ = nominal_;
  }
  return slid;
}

}  // namespace tracer::nmpc
