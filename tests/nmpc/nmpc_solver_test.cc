#include "plugins/execution/nmpc/nmpc_solver.h"

#include <random>

#include <gtest/gtest.h>

#include "plugins/execution/nmpc/ldlt_library.h"
#include "srb_test_problems.h"

namespace tracer::nmpc {
namespace {

using testing::Go2LikeParams;
using testing::MakeTrotProblem;
using testing::SrbTrotLoop;

SolverOptions Options(LinearSolverKind kind) {
  SolverOptions o;
  o.linear_solver = kind;
  o.max_solve_time_ms = 1e4;  // tests check iterations, not the wall clock
  return o;
}

class NmpcSolverTest : public ::testing::TestWithParam<LinearSolverKind> {};

TEST_P(NmpcSolverTest, ColdStartConvergesToAPlanInsideTheConstraints) {
  const NlpShape shape;
  NmpcSolver solver(Go2LikeParams(), shape, CostWeights(), Options(GetParam()));
  std::mt19937 rng(1);
  const NlpData d = MakeTrotProblem(shape, 0.2, 0.3, 0.0, 0.28, 0.1, &rng);
  const SolveOutcome out = solver.Solve(d, 0.0);
  ASSERT_TRUE(out.converged) << "status " << out.status;
  EXPECT_FALSE(out.used_fallback);
  EXPECT_LT(out.constraint_violation, 1e-4);
  for (int k = 0; k < shape.num_stages; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector3d f = solver.PlannedForceW(k, leg);
      if (!d.contacts[k][leg].in_stance) {
        EXPECT_EQ(f.norm(), 0.0) << "swing leg carries force";
        continue;
      }
      EXPECT_GE(f.z(), -1e-9);
      EXPECT_LE(f.z(), d.max_normal_force_N * (1 + 1e-6));
      EXPECT_LE(std::abs(f.x()), 0.5 * f.z() + 1e-6);
      EXPECT_LE(std::abs(f.y()), 0.5 * f.z() + 1e-6);
    }
  // Two stance legs in a trot carry the weight on average over the horizon.
  double fz = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) fz += solver.PlannedForceW(0, leg).z();
  EXPECT_NEAR(fz, Go2LikeParams().mass_kg * 9.81, 0.35 * Go2LikeParams().mass_kg * 9.81);
}

TEST_P(NmpcSolverTest, WarmStartedRecedingHorizonConvergesInFewIterations) {
  const NlpShape shape;
  NmpcSolver solver(Go2LikeParams(), shape, CostWeights(), Options(GetParam()));
  SrbTrotLoop loop(shape, 0.3, 0.3, 0.28);
  int warm_iterations = 0, warm_solves = 0;
  for (int i = 0; i < 100; ++i) {
    const SolveOutcome out = solver.Solve(loop.Data(), 0.02);
    ASSERT_TRUE(out.converged) << "solve " << i << " status " << out.status;
    if (i > 0) {
      EXPECT_TRUE(out.warm_started);
      warm_iterations += out.iterations;
      ++warm_solves;
    }
    loop.Step(solver);
  }
  EXPECT_LT(static_cast<double>(warm_iterations) / warm_solves, 8.0);
  // The body tracks the command in its own model.
  EXPECT_NEAR(loop.state()(StateIndex::kPos + 2), 0.28, 0.02);
  EXPECT_NEAR(loop.state()(StateIndex::kOmega + 2), 0.3, 0.1);
}

TEST_P(NmpcSolverTest, InterpolatedWarmStartAlsoConverges) {
  const NlpShape shape;
  SolverOptions o = Options(GetParam());
  o.rollout_warm_start = false;  // shift the old states instead of re-simulating
  NmpcSolver solver(Go2LikeParams(), shape, CostWeights(), o);
  SrbTrotLoop loop(shape, 0.3, 0.0, 0.28, /*mpc_period_s=*/0.01);  // half-stage shifts
  for (int i = 0; i < 40; ++i) {
    const SolveOutcome out = solver.Solve(loop.Data(), 0.01);
    ASSERT_TRUE(out.converged) << "solve " << i;
    loop.Step(solver);
  }
}

INSTANTIATE_TEST_SUITE_P(BothLinearSolvers, NmpcSolverTest,
                         ::testing::Values(LinearSolverKind::kMumps, LinearSolverKind::kLdlt),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(NmpcSolverCompareTest, LdltAndMumpsReachTheSameSolutions) {
  const NlpShape shape;
  NmpcSolver mumps(Go2LikeParams(), shape, CostWeights(), Options(LinearSolverKind::kMumps));
  NmpcSolver ldlt(Go2LikeParams(), shape, CostWeights(), Options(LinearSolverKind::kLdlt));
  SrbTrotLoop loop(shape, 0.2, -0.3, 0.26);
  for (int i = 0; i < 40; ++i) {
    const NlpData d = loop.Data();
    const SolveOutcome a = mumps.Solve(d, 0.02);
    const SolveOutcome b = ldlt.Solve(d, 0.02);
    ASSERT_TRUE(a.converged && b.converged) << "solve " << i;
    EXPECT_EQ(a.iterations, b.iterations) << "solve " << i << ": same inertia gives the same iterates";
    EXPECT_NEAR(a.cost, b.cost, 1e-6 * (1.0 + std::abs(a.cost))) << "solve " << i;
    double max_diff = 0.0;
    for (std::size_t j = 0; j < mumps.plan().x.size(); ++j)
      max_diff = std::max(max_diff, std::abs(mumps.plan().x[j] - ldlt.plan().x[j]));
    EXPECT_LT(max_diff, 1e-6) << "solve " << i;
    loop.Step(mumps);
  }
}

TEST(NmpcSolverFallbackTest, FailedSolveFallsBackToTheShiftedPreviousSolutionWithoutThrowing) {
  const NlpShape shape;
  SolverOptions o = Options(LinearSolverKind::kLdlt);
  NmpcSolver solver(Go2LikeParams(), shape, CostWeights(), o);
  SrbTrotLoop loop(shape, 0.3, 0.0, 0.28);
  ASSERT_TRUE(solver.Solve(loop.Data(), 0.0).converged);
  std::vector<std::array<Eigen::Vector3d, kNumLegs>> previous(shape.num_stages);
  for (int k = 0; k < shape.num_stages; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) previous[k][leg] = solver.PlannedForceW(k, leg);
  // One iteration cannot converge: the solve must fail, softly.
  o.max_iterations = 1;
  solver.SetOptions(o);
  loop.Step(solver);
  SolveOutcome out;
  ASSERT_NO_THROW(out = solver.Solve(loop.Data(), 0.02));
  EXPECT_FALSE(out.converged);
  EXPECT_TRUE(out.used_fallback);
  // The plan is the previous one shifted by one stage: where a leg is in
  // stance in both, stage k now carries the previous stage k+1's force.
  const NlpData d = loop.Data();
  int compared = 0;
  for (int k = 0; k + 1 < shape.num_stages; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!d.contacts[k][leg].in_stance || previous[k + 1][leg].z() < 1.0) continue;
      EXPECT_LT((solver.PlannedForceW(k, leg) - previous[k + 1][leg]).norm(), 0.1) << "stage " << k << " leg " << leg;
      ++compared;
    }
  EXPECT_GT(compared, 10);
}

}  // namespace
}  // namespace tracer::nmpc

namespace tracer::nmpc {
namespace {

TEST(LdltLibraryTest, TheLoadedLibraryIsThisPluginsLdlt) {
  NmpcSolver solver(Go2LikeParams(), NlpShape{}, CostWeights(), Options(LinearSolverKind::kLdlt));
  const std::string path = LoadedLdltLibrary();
  ASSERT_GE(path.size(), std::string("libtracer_nmpc_ldlt.so").size());
  EXPECT_EQ(path.substr(path.size() - std::string("libtracer_nmpc_ldlt.so").size()), "libtracer_nmpc_ldlt.so");
}

TEST(IpoptClockTest, IpoptsOwnClockCallsReachTheCheapReplacement) {
  // Ipopt times its components with Ipopt::CpuTime/SysTime; ipopt_clock.cc
  // replaces both (getrusage is a costly system call on our VMs). This
  // checks that the calls Ipopt makes internally resolve to the replacement.
  const NlpShape shape;
  NmpcSolver solver(Go2LikeParams(), shape, CostWeights(), Options(LinearSolverKind::kLdlt));
  std::mt19937 rng(4);
  const long before = NmpcSolver::IpoptClockCalls();
  ASSERT_TRUE(solver.Solve(MakeTrotProblem(shape, 0.2, 0.2, 0.0, 0.28, 0.0, &rng), 0.0).converged);
  EXPECT_GT(NmpcSolver::IpoptClockCalls(), before);
}

}  // namespace
}  // namespace tracer::nmpc

namespace tracer::nmpc {
namespace {

TEST(NmpcSolverFallbackTest, SolvesCutShortStillCarryTheirProgressForward) {
  // Three iterations per solve are not enough to converge from a cold
  // start, but each cut-short solve seeds the next with its last iterate, so
  // the receding-horizon sequence converges after a few solves instead of
  // falling back for ever.
  const NlpShape shape;
  SolverOptions o = Options(LinearSolverKind::kLdlt);
  o.max_iterations = 3;
  NmpcSolver solver(Go2LikeParams(), shape, CostWeights(), o);
  SrbTrotLoop loop(shape, 0.3, 0.0, 0.28);
  std::mt19937 rng(8);
  int converged_late = 0;
  for (int i = 0; i < 40; ++i) {
    SolveOutcome out;
    ASSERT_NO_THROW(out = solver.Solve(loop.Data(), 0.02));
    if (i == 0) {
      EXPECT_TRUE(out.used_fallback) << "three iterations cannot finish a cold start";
    }
    if (i >= 20) converged_late += out.converged ? 1 : 0;
    loop.Step(solver);
  }
  EXPECT_GE(converged_late, 15);
}

}  // namespace
}  // namespace tracer::nmpc
