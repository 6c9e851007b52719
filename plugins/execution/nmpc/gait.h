#pragma once
// Periodic gait: one phase variable φ ∈ [0, 1) advancing at 1/period; leg i
// is in stance while (φ + offset_i) mod 1 < duty factor. Changing the period
// changes only the rate of φ, so the schedule stays continuous when Θ asks
// for another period mid-stride.

#include <array>
#include <string>
#include <vector>

#include "plugins/execution/nmpc/srb_dynamics.h"

namespace tracer::nmpc {

/// Leg order of the robot model: front-left, front-right, rear-left, rear-right.
enum class Leg : int { kFL = 0, kFR = 1, kRL = 2, kRR = 3 };

enum class GaitKind { kTrot, kPace, kCrawl };
const char* ToString(GaitKind g);
/// Parses "trot" / "pace" / "crawl"; throws InputError otherwise.
GaitKind ParseGaitKind(const std::string& name);

struct GaitTiming {
  double period_s = 0.5;
  double duty_factor = 0.6;  ///< stance fraction of the cycle, (0, 1)
};

/// Nominal timing of each gait: trot 0.5 s, duty 0.6 (0.2 s swing); pace
/// 0.4 s, duty 0.75 (0.1 s swings, see README: marginal); crawl, one leg at a
/// time, 1.0 s, duty 0.8.
GaitTiming NominalTiming(GaitKind g);
/// Phase offset of each leg (trot: diagonals together; pace: sides together;
/// crawl: lateral sequence RL → FL → RR → FR, a quarter cycle apart).
std::array<double, kNumLegs> PhaseOffsets(GaitKind g);

/// Contact flags of every stage of a horizon.
using ContactSchedule = std::vector<std::array<bool, kNumLegs>>;

class GaitScheduler {
 public:
  explicit GaitScheduler(GaitKind kind = GaitKind::kTrot);

  GaitKind kind() const { return kind_; }
  void Reset(double phase = 0.0);
  /// Advances by dt with the given timing (which may change between calls).
  void Advance(double dt_s, const GaitTiming& timing);
  const GaitTiming& timing() const { return timing_; }
  double phase() const { return phase_; }

  /// Leg phase in [0, 1): stance on [0, duty), swing on [duty, 1).
  double LegPhase(int leg) const;
  bool InStance(int leg) const { return LegPhase(leg) < timing_.duty_factor; }
  /// Progress through the current swing, in [0, 1) (0 in stance).
  double SwingProgress(int leg) const;
  double stance_duration_s() const { return timing_.duty_factor * timing_.period_s; }
  double swing_duration_s() const { return (1.0 - timing_.duty_factor) * timing_.period_s; }
  /// Time until the leg next touches down (0 when in stance: it is down).
  double TimeToTouchdown(int leg) const;
  /// Time until the leg next lifts off.
  double TimeToLiftoff(int leg) const;

  /// Stance flags at t + k·dt, k = 0 … num_stages−1, at the current timing.
  ContactSchedule Predict(int num_stages, double dt_s) const;
  /// Stance flag of `leg` at t + dt_ahead_s at the current timing.
  bool InStanceAfter(int leg, double dt_ahead_s) const;

 private:
  GaitKind kind_;
  std::array<double, kNumLegs> offsets_;
  GaitTiming timing_;
  double phase_ = 0.0;
};

}  // namespace tracer::nmpc
