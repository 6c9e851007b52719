#pragma once
// Solves the centroidal NLP with Ipopt, warm-started from the shifted previous
// solution, and keeps the resulting plan. Never throws on non-convergence:
// every solve returns a SolveOutcome, and when a solve fails the plan becomes
// the shifted previous solution (the fallback). A solve that was only cut
// short (wall-clock guard, iteration limit) still hands its last iterate on
// as the next solve's starting point, so that progress is not lost while the
// fallback is applied.
//
// Ipopt 3.11 with MUMPS is not thread-safe: use at most one solver per
// thread at a time, and parallelise across processes.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/layers/messages.h"
#include "plugins/execution/nmpc/centroidal_nlp.h"
#include "plugins/execution/nmpc/ipopt_tnlp.h"

namespace tracer::nmpc {

/// Which sparse symmetric indefinite solver Ipopt uses for its KKT systems.
enum class LinearSolverKind {
  kMumps,  ///< Ipopt's stock MUMPS 5.5 (reference)
  kLdlt,   ///< this plugin's LDLᵀ behind the Pardiso API (libtracer_nmpc_ldlt.so)
};
const char* ToString(LinearSolverKind k);
/// Parses "mumps" / "ldlt"; throws InvalidArgument-style InputError otherwise.
LinearSolverKind ParseLinearSolverKind(const std::string& name);

/// Solver settings. Ipopt options are derived from these in one function
/// (nmpc_solver.cc, IpoptOptions) together with the reason for each.
struct SolverOptions {
  LinearSolverKind linear_solver = LinearSolverKind::kLdlt;
  SwingLegForces swing_leg_forces = SwingLegForces::kZeroForceMap;  ///< fixed at construction
  int max_iterations = 25;        ///< per solve
  double tolerance = 1e-3;        ///< Ipopt `tol` (scaled NLP error)
  double mu_init_warm = 1e-5;     ///< initial barrier parameter of warm-started solves
  /// Wall-clock guard, checked once per iteration: a hang guard, not a
  /// latency budget. A limit near the MPC period would make simulated
  /// results depend on the machine's load; max_iterations bounds the work
  /// deterministically instead.
  double max_solve_time_ms = 1000;
  bool warm_start = true;         ///< seed primal and dual variables from the shifted previous solution
  bool rollout_warm_start = true; ///< re-simulate the shifted forces from the new x0 (dynamics-feasible start)
  bool tune_allocator = false;    ///< keep glibc from trimming/mmapping (process-wide, see README)
  std::string ldlt_library;       ///< path of libtracer_nmpc_ldlt.so; empty = next to this build
};

/// What one solve did: the SolveRecord the controller records (status =
/// Ipopt ApplicationReturnStatus; converged = Solve_Succeeded or
/// Solved_To_Acceptable_Level; used_fallback = the plan is the shifted
/// previous solution; cost and max-norm violation of the returned plan;
/// t_s is set by the controller), plus what only the solver knows.
struct SolveOutcome : SolveRecord {
  bool warm_started = false;
};

class NmpcSolver {
 public:
  NmpcSolver(const SrbParams& params, const NlpShape& shape, const CostWeights& weights,
             const SolverOptions& options);
  ~NmpcSolver();
  NmpcSolver(const NmpcSolver&) = delete;
  NmpcSolver& operator=(const NmpcSolver&) = delete;

  /// Solves for `data`. `elapsed_s` is the time since the previous solve's
  /// x0, used to shift the previous solution onto the new horizon.
  SolveOutcome Solve(const NlpData& data, double elapsed_s);

  /// Replaces the options (the linear solver kind included); keeps the plan.
  void SetOptions(const SolverOptions& options);

  /// Forgets the previous solution (next solve is a cold start).
  void Reset();
  bool has_plan() const { return has_plan_; }

  const CentroidalNlp& nlp() const { return nlp_; }
  const SolverOptions& options() const { return options_; }

  /// World-frame force of `leg` over stage k of the current plan, N.
  Eigen::Vector3d PlannedForceW(int k, int leg) const;
  /// The primal-dual iterate of the current plan.
  const PrimalDual& plan() const { return plan_; }

  /// Calls Ipopt has made to this plugin's replacement of its CPU clocks
  /// (ipopt_clock.cc) in this process; stays 0 if the replacement is not
  /// the one Ipopt resolves.
  static long IpoptClockCalls();

 private:
  void BuildWarmStart(const NlpData& data, double elapsed_s);
  void ApplyOptions(bool warm, bool same_structure);

  struct IpoptHandle;  // the IpoptApplication, kept out of this header

  CentroidalNlp nlp_;
  SolverOptions options_;
  std::unique_ptr<IpoptHandle> ipopt_;

  void RememberSeed(const PrimalDual& iterate, const NlpData& data);

  bool has_plan_ = false;
  bool ipopt_has_structure_ = false;  ///< a previous solve set up Ipopt for this (constant) structure
  bool options_applied_ = false;      ///< Ipopt holds options_ for applied_key_
  int applied_key_ = -1;
  PrimalDual plan_;      ///< current plan (solution or fallback)
  PrimalDual start_;     ///< starting iterate of the solve in progress
  PrimalDual solution_;  ///< Ipopt's final iterate of the solve in progress
  std::vector<std::array<Eigen::Vector3d, kNumLegs>> plan_forces_W_;
  State plan_x0_ = State::Zero();
  // What the next solve starts from: the plan, or the last iterate of a solve
  // that was cut short. Forces and contact flags are kept in physical terms
  // so that a shift can re-express them under the next solve's contact
  // frames and schedule.
  PrimalDual seed_;
  std::vector<std::array<Eigen::Vector3d, kNumLegs>> seed_forces_W_;
  std::vector<std::array<bool, kNumLegs>> seed_stance_;
};

}  // namespace tracer::nmpc
