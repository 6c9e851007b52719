// The LDLᵀ behind the Pardiso API is checked against dense linear algebra
// and against MUMPS (the solver Ipopt uses by default) on the KKT matrices
// Ipopt factorises for this NMPC: same solutions, same inertia.

#include "plugins/execution/nmpc/sparse_ldlt.h"

#include <dmumps_c.h>

#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <gtest/gtest.h>

#include "plugins/execution/nmpc/centroidal_nlp.h"
#include "srb_test_problems.h"

namespace tracer::nmpc {
namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct Lower {
  SpMat L;  // lower triangle incl. diagonal, compressed
  explicit Lower(const SpMat& full) : L(full.triangularView<Eigen::Lower>()) { L.makeCompressed(); }
};

// Solution and number of negative pivots from MUMPS (symmetric indefinite).
struct MumpsResult {
  Eigen::VectorXd x;
  int negative_pivots = -1;
};

MumpsResult SolveWithMumps(const SpMat& full, const Eigen::VectorXd& b) {
  Lower low(full);
  std::vector<int> irn, jcn;
  std::vector<double> a;
  for (int j = 0; j < low.L.outerSize(); ++j)
    for (SpMat::InnerIterator it(low.L, j); it; ++it) {
      irn.push_back(it.row() + 1);
      jcn.push_back(j + 1);
      a.push_back(it.value());
    }
  DMUMPS_STRUC_C id{};
  id.comm_fortran = -987654;  // MPI_COMM_WORLD of the sequential MUMPS
  id.par = 1;
  id.sym = 2;  // general symmetric (indefinite)
  id.job = -1;
  dmumps_c(&id);
  id.icntl[0] = id.icntl[1] = id.icntl[2] = -1;  // silent
  id.icntl[3] = 0;
  id.n = static_cast<int>(full.rows());
  id.nnz = static_cast<long>(a.size());
  id.irn = irn.data();
  id.jcn = jcn.data();
  id.a = a.data();
  Eigen::VectorXd rhs = b;
  id.rhs = rhs.data();
  id.job = 6;  // analyse + factorise + solve
  dmumps_c(&id);
  MumpsResult r;
  if (id.infog[0] == 0) {
    r.x = rhs;
    r.negative_pivots = id.infog[11];
  }
  id.job = -2;
  dmumps_c(&id);
  return r;
}

struct LdltResult {
  bool ok = false;
  SparseLdlt::Method method = SparseLdlt::Method::kGeneralSparse;
  Eigen::VectorXd x;
  int positive = 0, negative = 0;
};

LdltResult SolveWithLdlt(const SpMat& full, const Eigen::VectorXd& b) {
  Lower low(full);
  SparseLdlt ldlt;
  ldlt.Analyze(static_cast<int>(full.rows()), low.L.outerIndexPtr(), low.L.innerIndexPtr(), low.L.valuePtr());
  LdltResult r;
  r.method = ldlt.method();
  r.ok = ldlt.Factorize(low.L.valuePtr());
  if (!r.ok) return r;
  r.x = b;
  ldlt.Solve(r.x.data());
  r.positive = ldlt.num_positive_pivots();
  r.negative = ldlt.num_negative_pivots();
  return r;
}

// The augmented system Ipopt 3.11 builds with perturb_always_cd:
//   [ W+Σx+δx   0       J_cᵀ  J_dᵀ ]
//   [ 0         Σs+δx   0     −I   ]
//   [ J_c       0       −δc   0    ]
//   [ J_d       −I      0     −δc  ]
// over free variables (swing-leg forces, fixed at 0, removed).
SpMat IpoptKkt(const CentroidalNlp& nlp, const std::vector<double>& z, std::mt19937* rng, int* n_primal,
               int* n_dual) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> xl(n), xu(n), gl(m), gu(m);
  nlp.Bounds(xl.data(), xu.data(), gl.data(), gu.data());
  std::vector<int> var_map(n, -1), eq_map(m, -1), ineq_map(m, -1);
  int nx = 0, nc = 0, nd = 0;
  for (int i = 0; i < n; ++i)
    if (xl[i] != xu[i]) var_map[i] = nx++;
  for (int i = 0; i < m; ++i) (gl[i] == gu[i] ? eq_map[i] = nc++ : ineq_map[i] = nd++);
  std::uniform_real_distribution<double> logu(-4.0, 2.0);
  const double delta_x = 1e-8, delta_c = 1e-8;
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> h(nlp.hessian_nonzeros());
  nlp.Hessian(1.0, h.data());  // diagonal
  for (int i = 0; i < n; ++i) {
    if (var_map[i] < 0) continue;
    const double barrier = xl[i] > -1e18 ? std::pow(10.0, logu(*rng)) : 0.0;
    t.emplace_back(var_map[i], var_map[i], h[i] + barrier + delta_x);
  }
  const int s0 = nx, yc0 = nx + nd, yd0 = nx + nd + nc, dim = nx + nd + nc + nd;
  for (int j = 0; j < nd; ++j) {
    t.emplace_back(s0 + j, s0 + j, std::pow(10.0, logu(*rng)) + delta_x);
    t.emplace_back(yd0 + j, s0 + j, -1.0);
    t.emplace_back(s0 + j, yd0 + j, -1.0);
    t.emplace_back(yd0 + j, yd0 + j, -delta_c);
  }
  for (int j = 0; j < nc; ++j) t.emplace_back(yc0 + j, yc0 + j, -delta_c);
  std::vector<int> rows(nlp.jacobian_nonzeros()), cols(nlp.jacobian_nonzeros());
  std::vector<double> vals(nlp.jacobian_nonzeros());
  nlp.JacobianStructure(rows.data(), cols.data());
  nlp.Jacobian(z.data(), vals.data());
  for (int e = 0; e < nlp.jacobian_nonzeros(); ++e) {
    const int c = var_map[cols[e]];
    if (c < 0) continue;
    const int r = eq_map[rows[e]] >= 0 ? yc0 + eq_map[rows[e]] : yd0 + ineq_map[rows[e]];
    t.emplace_back(r, c, vals[e]);
    t.emplace_back(c, r, vals[e]);
  }
  SpMat K(dim, dim);
  K.setFromTriplets(t.begin(), t.end());
  *n_primal = nx + nd;
  *n_dual = nc + nd;
  return K;
}

// A random quasi-definite matrix; `coupled_primal` adds primal-primal
// entries (a non-diagonal Hessian block), which forces the general method.
Eigen::MatrixXd RandomQuasiDefinite(std::mt19937* rng, bool coupled_primal) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n1 = 30, n2 = 20, n = n1 + n2;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n1; ++i) A(i, i) = 1.0 + std::abs(u(*rng)) * 10;
  for (int i = n1; i < n; ++i) A(i, i) = -(1e-3 + std::abs(u(*rng)));
  for (int e = 0; e < 120; ++e) {
    const int i = n1 + static_cast<int>((*rng)() % n2), j = static_cast<int>((*rng)() % n1);
    A(i, j) = A(j, i) = u(*rng);
  }
  if (coupled_primal)
    for (int i = 0; i + 1 < n1; ++i) A(i, i + 1) = A(i + 1, i) = 0.3 * u(*rng);
  return A;
}

void ExpectMatchesDense(const Eigen::MatrixXd& A, SparseLdlt::Method expected_method, unsigned seed) {
  const SpMat S = A.sparseView();
  const Eigen::VectorXd b = Eigen::VectorXd::Random(A.rows());
  const LdltResult r = SolveWithLdlt(S, b);
  ASSERT_TRUE(r.ok) << "seed " << seed;
  EXPECT_EQ(r.method, expected_method) << "seed " << seed;
  EXPECT_LT((A * r.x - b).norm(), 1e-10 * b.norm()) << "seed " << seed;
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  EXPECT_EQ(r.negative, (eig.array() < 0).count()) << "seed " << seed;
  EXPECT_EQ(r.positive, (eig.array() > 0).count()) << "seed " << seed;
}

TEST(SparseLdltTest, PrimalSchurMatchesDenseSolveAndInertia) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    ExpectMatchesDense(RandomQuasiDefinite(&rng, false), SparseLdlt::Method::kPrimalSchur, seed);
  }
}

TEST(SparseLdltTest, GeneralMethodMatchesDenseSolveAndInertia) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    ExpectMatchesDense(RandomQuasiDefinite(&rng, true), SparseLdlt::Method::kGeneralSparse, seed);
  }
}

TEST(SparseLdltTest, ASecondAnalysisOfThePatternComesFromTheCache) {
  std::mt19937 rng(77);
  const Eigen::MatrixXd A = RandomQuasiDefinite(&rng, false);
  const Lower low(A.sparseView());
  SparseLdlt first, second;
  first.Analyze(static_cast<int>(A.rows()), low.L.outerIndexPtr(), low.L.innerIndexPtr(), low.L.valuePtr());
  const long hits = SparseLdlt::analysis_cache_hits();
  second.Analyze(static_cast<int>(A.rows()), low.L.outerIndexPtr(), low.L.innerIndexPtr(), low.L.valuePtr());
  EXPECT_EQ(SparseLdlt::analysis_cache_hits(), hits + 1);
  ASSERT_TRUE(second.Factorize(low.L.valuePtr()));
  Eigen::VectorXd x = Eigen::VectorXd::Ones(A.rows());
  second.Solve(x.data());
  EXPECT_LT((A * x - Eigen::VectorXd::Ones(A.rows())).norm(), 1e-10 * A.rows());
}

TEST(SparseLdltTest, PrimalSchurReportsAZeroPivot) {
  // A dual node with nothing to couple to and an explicit zero diagonal: S = 0.
  SpMat A(3, 3);
  const std::vector<Eigen::Triplet<double>> t = {{0, 0, 2.0}, {1, 1, 0.0}, {2, 2, -1.0}};
  A.setFromTriplets(t.begin(), t.end());
  SparseLdlt ldlt;
  const Lower low(A);
  ldlt.Analyze(3, low.L.outerIndexPtr(), low.L.innerIndexPtr(), low.L.valuePtr());
  ASSERT_EQ(ldlt.method(), SparseLdlt::Method::kPrimalSchur);
  EXPECT_FALSE(ldlt.Factorize(low.L.valuePtr()));
}

TEST(SparseLdltTest, GeneralMethodReportsAZeroPivot) {
  Eigen::MatrixXd A(3, 3);
  A << 1, 1, 0,  //
      1, 1, 0,   //
      0, 0, 2;   // singular leading 2x2 block: the second pivot is exactly zero
  SparseLdlt ldlt;
  const Lower low(A.sparseView());
  ldlt.Analyze(3, low.L.outerIndexPtr(), low.L.innerIndexPtr(), low.L.valuePtr());
  ASSERT_EQ(ldlt.method(), SparseLdlt::Method::kGeneralSparse);
  EXPECT_FALSE(ldlt.Factorize(low.L.valuePtr()));
}

TEST(SparseLdltTest, MatchesMumpsOnTheNmpcKktMatrices) {
  const NlpShape shape;
  CentroidalNlp nlp(testing::Go2LikeParams(), shape, CostWeights());
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    nlp.SetData(testing::MakeTrotProblem(shape, 0.05 * seed, 0.3, 0.3, 0.28, 0.3, &rng));
    std::vector<double> z(nlp.num_variables());
    nlp.InitialGuess(z.data());
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    for (double& v : z) v += u(rng) * std::abs(v) + 0.01 * u(rng);
    int n_primal = 0, n_dual = 0;
    const SpMat K = IpoptKkt(nlp, z, &rng, &n_primal, &n_dual);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(K.rows());
    const LdltResult ours = SolveWithLdlt(K, b);
    const MumpsResult mumps = SolveWithMumps(K, b);
    ASSERT_TRUE(ours.ok) << "seed " << seed;
    EXPECT_EQ(ours.method, SparseLdlt::Method::kPrimalSchur) << "seed " << seed;
    ASSERT_GE(mumps.negative_pivots, 0) << "MUMPS failed, seed " << seed;
    EXPECT_EQ(ours.negative, mumps.negative_pivots) << "seed " << seed;
    EXPECT_EQ(ours.negative, n_dual) << "seed " << seed;
    EXPECT_EQ(ours.positive, n_primal) << "seed " << seed;
    EXPECT_LT((ours.x - mumps.x).norm(), 1e-7 * (1.0 + mumps.x.norm())) << "seed " << seed;
    // Backward error no worse than MUMPS's own (these systems carry 1e-8
    // regularisation blocks, so neither solver reaches machine precision).
    const double mumps_residual = (K * mumps.x - b).norm();
    EXPECT_LT((K * ours.x - b).norm(), 10.0 * mumps_residual + 1e-12 * b.norm()) << "seed " << seed;
  }
}

}  // namespace
}  // namespace tracer::nmpc
