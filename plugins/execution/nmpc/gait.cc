#include "plugins/execution/nmpc/gait.h"

#include <cmath>

#include "core/common/check.h"
#include "core/common/error.h"

namespace tracer::nmpc {
namespace {
double Wrap01(double x) { return x - std::floor(x); }
}  // namespace

const char* ToString(GaitKind g) {
  switch (g) {
    case GaitKind::kTrot: return "trot";
    case GaitKind::kPace: return "pace";
    case GaitKind::kCrawl: return "crawl";
  }
  return "unknown";
}

GaitKind ParseGaitKind(const std::string& name) {
  if (name == "trot") return GaitKind::kTrot;
  if (name == "pace") return GaitKind::kPace;
  if (name == "crawl") return GaitKind::kCrawl;
  throw InputError("nmpc gait: expected \"trot\", \"pace\" or \"crawl\", found \"" + name + "\"");
}

GaitTiming NominalTiming(GaitKind g) {
  switch (g) {
    case GaitKind::kTrot: return {0.5, 0.6};
    // Two legs on one side hold a roll moment of m g times half the track:
    // short swings with long four-leg overlaps keep it recoverable.
    case GaitKind::kPace: return {0.4, 0.75};
    case GaitKind::kCrawl: return {1.0, 0.8};
  }
  return {0.5, 0.6};
}

std::array<double, kNumLegs> PhaseOffsets(GaitKind g) {
  switch (g) {
    case GaitKind::kTrot: return {0.0, 0.5, 0.5, 0.0};
    case GaitKind::kPace: return {0.0, 0.5, 0.0, 0.5};
    case GaitKind::kCrawl: return {0.5, 0.0, 0.75, 0.25};
  }
  return {0.0, 0.0, 0.0, 0.0};
}

GaitScheduler::GaitScheduler(GaitKind kind)
    : kind_(kind), offsets_(PhaseOffsets(kind)), timing_(NominalTiming(kind)) {}

void GaitScheduler::Reset(double phase) { phase_ = Wrap01(phase); }

void GaitScheduler::Advance(double dt_s, const GaitTiming& timing) {
  TRACER_CHECK_MSG(timing.period_s > 0.0 && timing.duty_factor > 0.0 && timing.duty_factor < 1.0,
                   "gait timing out of range: period " << timing.period_s << " s, duty " << timing.duty_factor);
  timing_ = timing;
  phase_ = Wrap01(phase_ + dt_s / timing.period_s);
}

double GaitScheduler::LegPhase(int leg) const { return Wrap01(phase_ + offsets_[leg]); }

double GaitScheduler::SwingProgress(int leg) const {
  return InStance(leg) ? 0.0 : (LegPhase(leg) - timing_.duty_factor) / (1.0 - timing_.duty_factor);
}

double GaitScheduler::TimeToTouchdown(int leg) const {
  if (InStance(leg)) return 0.0;
  return (1.0 - LegPhase(leg)) * timing_.period_s;
}

double GaitScheduler::TimeToLiftoff(int leg) const {
  const double p = LegPhase(leg);
  const double d = timing_.duty_factor;
  return (p < d ? d - p : 1.0 - p + d) * timing_.period_s;
}

bool GaitScheduler::InStanceAfter(int leg, double dt_ahead_s) const {
  return Wrap01(phase_ + offsets_[leg] + dt_ahead_s / timing_.period_s) < timing_.duty_factor;
}

ContactSchedule GaitScheduler::Predict(int num_stages, double dt_s) const {
  ContactSchedule s(num_stages);
  for (int k = 0; k < num_stages; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) s[k][leg] = InStanceAfter(leg, k * dt_s);
  return s;
}

}  // namespace tracer::nmpc
