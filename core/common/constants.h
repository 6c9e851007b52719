#pragma once
// Physical constants and the timing defaults every part of the project
// starts from, in one place (a spec's "timing" block overrides the timing;
// docs/spec_format.md).

namespace tracer {

/// Standard gravity, m/s² (world z up: the acceleration is −kGravity_mps2 z).
inline constexpr double kGravity_mps2 = 9.81;
/// Physics step, s: keep ≤ 0.002 (the robot collapses at 5 ms, docs/simulation.md).
inline constexpr double kDefaultDtSim_s = 0.002;
/// Strategy decision interval Δt_HL, s (the paper's 0.2 s).
inline constexpr double kDefaultDtDecision_s = 0.2;

}  // namespace tracer
