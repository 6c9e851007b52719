#include "plugins/execution/nmpc/nmpc_solver.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <variant>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>

#include "core/common/check.h"
#include "core/common/error.h"
#include "plugins/execution/nmpc/ldlt_library.h"

namespace tracer::nmpc {
namespace {

using Clock = std::chrono::steady_clock;

struct IpoptOption {
  const char* name;
  std::variant<std::string, int, double> value;
  const char* reason;
};

// Every Ipopt option this plugin sets, in one place, each with its reason.
// `warm` selects the warm-start variant of the few options that differ;
// `same_structure` says the NLP's structure is that of the previous solve.
std::vector<IpoptOption> IpoptOptions(const SolverOptions& o, bool warm, bool same_structure) {
  std::vector<IpoptOption> opts = {
      {"print_level", 0, "library code never prints"},
      {"sb", std::string("yes"), "no banner on the first solve"},
      {"linear_solver", std::string(o.linear_solver == LinearSolverKind::kMumps ? "mumps" : "pardiso"),
       "'pardiso' is served by libtracer_nmpc_ldlt.so through Ipopt's Pardiso loader"},
      {"hessian_approximation", std::string("exact"),
       "eval_h supplies the Gauss-Newton Hessian; limited-memory needs hundreds of iterations here"},
      {"hessian_constant", std::string("yes"),
       "the Gauss-Newton Hessian of a quadratic cost is constant: evaluate it once per solve"},
      {"jac_d_constant", std::string("yes"), "the only inequalities, f_n <= f_max, are linear"},
      {"nlp_scaling_method", std::string("none"),
       "the NLP is scaled by construction (forces in body weights); gradient-based scaling would "
       "change per solve and with it the meaning of tol"},
      {"fixed_variable_treatment", std::string("make_parameter"),
       "with swing_leg_forces = bounded_at_zero the swing legs' coefficients are fixed at 0: remove "
       "them from the KKT system (no fixed variables otherwise)"},
      {"tol", o.tolerance,
       "control accuracy, not more: at 1e-3 the optimality error is far below what the state estimate "
       "and the single-rigid-body model can resolve"},
      {"constr_viol_tol", 1e-4, "dynamics defects below 1e-4 (m, m/s, rad) are below model error"},
      {"dual_inf_tol", 1e-2, "absolute dual infeasibility; cost weights are O(1..1e4)"},
      {"compl_inf_tol", 1e-3, "complementarity of force coefficients (body weights), ~0.15 N for a Go2"},
      {"acceptable_tol", 1e-2, "a stalled solve is still a usable plan at this level"},
      {"acceptable_iter", 3, "stop after 3 consecutive acceptable iterates rather than spin"},
      {"max_iter", o.max_iterations, "bounded latency"},
      {"mu_strategy", std::string("monotone"),
       "with a warm start close to the solution, Fiacco-McCormick from a small mu_init "
       "converges in a few iterations"},
      {"check_derivatives_for_naninf", std::string("no"), "derivatives are finite by construction"},
      {"fast_step_computation", std::string("yes"),
       "both linear solvers return accurate steps (the LDL^T is checked against MUMPS in the tests): "
       "skip the residual computation and iterative refinement of every step"},
  };
  if (o.linear_solver == LinearSolverKind::kLdlt) {
    opts.push_back({"perturb_always_cd", std::string("yes"),
                    "keeps the constraint block regularised so that the KKT matrix is quasi-definite "
                    "and the pivot-free LDL^T exists in any symmetric order"});
  }
  opts.push_back({"warm_start_same_structure", std::string(same_structure ? "yes" : "no"),
                  same_structure ? "re-solve of the identical structure: Ipopt keeps its spaces, KKT pattern "
                                   "and linear-solver analysis"
                                 : "first solve, or a structure that changed with the contact schedule"});
  if (warm) {
    opts.push_back({"warm_start_init_point", std::string("yes"), "start from the shifted previous primal-dual solution"});
    opts.push_back({"mu_init", o.mu_init_warm, "the shifted solution is near-optimal: a large mu would push it away"});
    opts.push_back({"warm_start_bound_push", 1e-5, "keep the shifted forces where they are"});
    opts.push_back({"warm_start_bound_frac", 1e-5, "keep the shifted forces where they are"});
    opts.push_back({"warm_start_slack_bound_push", 1e-5, "keep the shifted slacks where they are"});
    opts.push_back({"warm_start_slack_bound_frac", 1e-5, "keep the shifted slacks where they are"});
    opts.push_back({"warm_start_mult_bound_push", 1e-5, "keep the shifted multipliers where they are"});
  } else {
    opts.push_back({"warm_start_init_point", std::string("no"), "no previous solution: Ipopt's own initialisation"});
    opts.push_back({"mu_init", 0.1, "Ipopt's default for a cold start"});
  }
  return opts;
}

// glibc returns freed heap to the kernel eagerly, and a solver that
// allocates and frees its work vectors every solve then pays for brk()
// shrinking and fresh page faults; a prototype halved its solve time with
// these settings (design/facts.md). With this plugin's structure-preserving
// re-solves we measured no difference (README), hence off by default.
void TuneAllocatorOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
    mallopt(M_TOP_PAD, 16 * 1024 * 1024);
    mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  });
}

bool IsConverged(Ipopt::ApplicationReturnStatus s) {
  return s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
}

// Linear interpolation weight helper: value at fractional index t of a
// sequence sampled at integers 0..last (clamped).
struct Lerp {
  int i0, i1;
  double a;
};
Lerp At(double t, int last) {
  t = std::clamp(t, 0.0, static_cast<double>(last));
  const int i0 = std::min(static_cast<int>(std::floor(t)), last);
  const int i1 = std::min(i0 + 1, last);
  return {i0, i1, t - i0};
}

}  // namespace

extern "C" long tracer_nmpc_ipopt_clock_calls();  // ipopt_clock.cc

long NmpcSolver::IpoptClockCalls() { return tracer_nmpc_ipopt_clock_calls(); }

const char* ToString(LinearSolverKind k) { return k == LinearSolverKind::kMumps ? "mumps" : "ldlt"; }

LinearSolverKind ParseLinearSolverKind(const std::string& name) {
  if (name == "mumps") return LinearSolverKind::kMumps;
  if (name == "ldlt") return LinearSolverKind::kLdlt;
  throw InputError("nmpc linear_solver: expected \"mumps\" or \"ldlt\", found \"" + name + "\"");
}

struct NmpcSolver::IpoptHandle {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<CentroidalTnlp> tnlp;  // one adapter for every solve (ReOptimizeTNLP needs it)
};

NmpcSolver::NmpcSolver(const SrbParams& params, const NlpShape& shape, const CostWeights& weights,
                       const SolverOptions& options)
    : nlp_(params, shape, weights, options.swing_leg_forces),
      options_(options),
      ipopt_(std::make_unique<IpoptHandle>()) {
  if (options_.tune_allocator) TuneAllocatorOnce();
  if (options_.linear_solver == LinearSolverKind::kLdlt) LoadLdltLibrary(options_.ldlt_library);
  ipopt_->app = IpoptApplicationFactory();
  ipopt_->tnlp = new CentroidalTnlp(nlp_);
  ApplyOptions(false, false);
  // Initialize("") reads no option file: a stray ipopt.opt in the working
  // directory must not change the controller.
  const Ipopt::ApplicationReturnStatus init = ipopt_->app->Initialize("");
  TRACER_CHECK_MSG(init == Ipopt::Solve_Succeeded, "Ipopt initialisation failed with status " << init);
  plan_.Resize(nlp_.num_variables(), nlp_.num_constraints());
  start_.Resize(nlp_.num_variables(), nlp_.num_constraints());
}

NmpcSolver::~NmpcSolver() = default;

void NmpcSolver::ApplyOptions(bool warm, bool same_structure) {
  // Setting an option costs string look-ups; only the two flags can change
  // between solves, so skip the work when they and the options did not.
  const int key = (warm ? 1 : 0) | (same_structure ? 2 : 0);
  if (key == applied_key_ && options_applied_) return;
  applied_key_ = key;
  options_applied_ = true;
  Ipopt::OptionsList& list = *ipopt_->app->Options();
  for (const IpoptOption& opt : IpoptOptions(options_, warm, same_structure)) {
    bool ok = false;
    if (const auto* s = std::get_if<std::string>(&opt.value)) ok = list.SetStringValue(opt.name, *s);
    if (const auto* i = std::get_if<int>(&opt.value)) ok = list.SetIntegerValue(opt.name, *i);
    if (const auto* d = std::get_if<double>(&opt.value)) ok = list.SetNumericValue(opt.name, *d);
    TRACER_CHECK_MSG(ok, "Ipopt rejected option " << opt.name);
  }
}

void NmpcSolver::Reset() { has_plan_ = false; }

void NmpcSolver::SetOptions(const SolverOptions& options) {
  TRACER_CHECK_MSG(options.swing_leg_forces == options_.swing_leg_forces,
                   "swing_leg_forces is fixed when the solver is built");
  if (options.linear_solver == LinearSolverKind::kLdlt) LoadLdltLibrary(options.ldlt_library);
  // Another linear solver means new Ipopt objects: no structure reuse.
  if (options.linear_solver != options_.linear_solver) ipopt_has_structure_ = false;
  options_ = options;
  options_applied_ = false;
}

void NmpcSolver::BuildWarmStart(const NlpData& data, double elapsed_s) {
  const int N = nlp_.shape().num_stages;
  const double shift = std::max(0.0, elapsed_s / nlp_.shape().dt_s);
  const double mu = options_.mu_init_warm;
  std::fill(start_.z_U.begin(), start_.z_U.end(), 0.0);

  for (int k = 0; k < N; ++k) {
    // Forces are piecewise constant over a stage: take the old stage that
    // covers the new stage's start.
    const int old_k = std::min(static_cast<int>(std::floor(k + shift + 1e-9)), N - 1);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int i0 = CentroidalNlp::ForceIndex(k, leg);
      const bool stance = data.contacts[k][leg].in_stance;
      Eigen::Vector4d lambda = Eigen::Vector4d::Zero();
      Eigen::Vector4d z = Eigen::Vector4d::Zero();
      if (stance) {
        if (seed_stance_[old_k][leg]) {
          lambda = nlp_.CoefficientsForForce(k, leg, seed_forces_W_[old_k][leg]);
          const int o0 = CentroidalNlp::ForceIndex(old_k, leg);
          for (int e = 0; e < kEdgesPerLeg; ++e) z(e) = seed_.z_L[o0 + e];
        } else {
          // Newly in stance over this stage: start from the static split.
          lambda.setConstant(nlp_.NominalCoefficient(k));
        }
        for (int e = 0; e < kEdgesPerLeg; ++e) lambda(e) = std::max(lambda(e), 1e-4);
      } else {
        lambda.setConstant(nlp_.SwingCoefficientStart(mu));  // 0 when bounded at zero (removed by Ipopt)
      }
      for (int e = 0; e < kEdgesPerLeg; ++e)
        if (z(e) <= 0.0 && lambda(e) > 0.0) z(e) = mu / lambda(e);  // on the central path of the new mu
      for (int e = 0; e < kEdgesPerLeg; ++e) {
        start_.x[i0 + e] = lambda(e);
        start_.z_L[i0 + e] = z(e);
      }
    }
    // Multipliers of the stage's constraints.
    for (int i = 0; i < kConstraintsPerStage; ++i)
      start_.lambda[k * kConstraintsPerStage + i] = seed_.lambda[old_k * kConstraintsPerStage + i];
    // State multipliers' bound duals are unused (states are unbounded).
    for (int i = 0; i < kStateSize; ++i) start_.z_L[CentroidalNlp::StateAfterStage(k) + i] = 0.0;
  }

  // States: either re-simulate the shifted forces from the new x0 (the start
  // then satisfies the dynamics exactly) or interpolate the seed's trajectory.
  if (options_.rollout_warm_start) {
    const SrbDynamics dyn(nlp_.params());
    State x = data.x0;
    std::array<Eigen::Vector3d, kNumLegs> f_W, p_foot;
    for (int k = 0; k < N; ++k) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        f_W[leg] = nlp_.ForceW(start_.x.data(), k, leg);
        p_foot[leg] = data.contacts[k][leg].p_W_foot;
      }
      x = x + nlp_.shape().dt_s * dyn.Derivative(x, f_W, p_foot);
      Eigen::Map<State>(start_.x.data() + CentroidalNlp::StateAfterStage(k)) = x;
    }
  } else {
    for (int k = 0; k < N; ++k) {
      const Lerp l = At(k + 1 + shift, N);
      const auto seed_state = [&](int node) -> State {
        return node == 0 ? plan_x0_ : State(Eigen::Map<const State>(seed_.x.data() + CentroidalNlp::StateAfterStage(node - 1)));
      };
      const State a = seed_state(l.i0), b = seed_state(l.i1);
      Eigen::Map<State>(start_.x.data() + CentroidalNlp::StateAfterStage(k)) = (1.0 - l.a) * a + l.a * b;
    }
  }
}

SolveOutcome NmpcSolver::Solve(const NlpData& data, double elapsed_s) {
  const Clock::time_point t0 = Clock::now();
  nlp_.SetData(data);
  const bool warm = options_.warm_start && has_plan_;
  if (warm) {
    BuildWarmStart(data, elapsed_s);
  } else {
    nlp_.InitialGuess(start_.x.data());
  }
  // With swing legs mapped to zero force the structure never changes, and a
  // re-solve can keep all of Ipopt's set-up.
  const bool same_structure =
      ipopt_has_structure_ && nlp_.swing_leg_forces() == SwingLegForces::kZeroForceMap;
  ApplyOptions(warm, same_structure);

  const Clock::time_point deadline =
      t0 + std::chrono::microseconds(static_cast<long>(options_.max_solve_time_ms * 1000.0));
  CentroidalTnlp& tnlp = *ipopt_->tnlp;
  solution_.x.clear();  // filled by finalize_solution (capacity kept)
  tnlp.Prepare(&start_, warm, &solution_, deadline);
  const Ipopt::SmartPtr<Ipopt::TNLP> as_tnlp = GetRawPtr(ipopt_->tnlp);
  const Ipopt::ApplicationReturnStatus status =
      same_structure ? ipopt_->app->ReOptimizeTNLP(as_tnlp) : ipopt_->app->OptimizeTNLP(as_tnlp);
  ipopt_has_structure_ = true;

  SolveOutcome out;
  out.status = static_cast<int>(status);
  out.converged = IsConverged(status) && static_cast<int>(solution_.x.size()) == nlp_.num_variables();
  out.warm_started = warm;
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = ipopt_->app->Statistics();
  out.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;

  const int N = nlp_.shape().num_stages;
  if (out.converged) {
    std::swap(plan_, solution_);  // keeps both buffers allocated
    out.cost = tnlp.final_cost();
    RememberSeed(plan_, data);
  } else {
    // Fallback: the shifted previous solution (or the cold guess) is applied.
    plan_ = start_;
    out.used_fallback = true;
    out.cost = nlp_.Cost(plan_.x.data());
    // A solve stopped by the clock or the iteration limit was converging:
    // its last iterate is the better start for the next one.
    const bool cut_short =
        status == Ipopt::User_Requested_Stop || status == Ipopt::Maximum_Iterations_Exceeded;
    const bool usable = cut_short && static_cast<int>(solution_.x.size()) == nlp_.num_variables() &&
                        std::all_of(solution_.x.begin(), solution_.x.end(), [](double v) { return std::isfinite(v); });
    RememberSeed(usable ? solution_ : plan_, data);
  }
  out.constraint_violation = nlp_.ConstraintViolation(plan_.x.data());
  plan_forces_W_.resize(N);
  for (int k = 0; k < N; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) plan_forces_W_[k][leg] = nlp_.ForceW(plan_.x.data(), k, leg);
  plan_x0_ = data.x0;
  has_plan_ = true;
  out.solve_time_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

void NmpcSolver::RememberSeed(const PrimalDual& iterate, const NlpData& data) {
  const int N = nlp_.shape().num_stages;
  seed_ = iterate;
  seed_forces_W_.resize(N);
  seed_stance_.resize(N);
  for (int k = 0; k < N; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      seed_forces_W_[k][leg] = nlp_.ForceW(seed_.x.data(), k, leg);
      seed_stance_[k][leg] = data.contacts[k][leg].in_stance;
    }
}

Eigen::Vector3d NmpcSolver::PlannedForceW(int k, int leg) const {
  TRACER_CHECK(has_plan_ && k >= 0 && k < nlp_.shape().num_stages && leg >= 0 && leg < kNumLegs);
  return plan_forces_W_[k][leg];
}


}  // namespace tracer::nmpc
