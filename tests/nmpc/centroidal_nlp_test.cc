#include "plugins/execution/nmpc/centroidal_nlp.h"

#include <random>
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "core/common/check.h"
#include "srb_test_problems.h"

namespace tracer::nmpc {
namespace {

using testing::Go2LikeParams;
using testing::MakeTrotProblem;

// A point with every variable perturbed (forces positive), seeded.
std::vector<double> RandomPoint(const CentroidalNlp& nlp, std::mt19937* rng) {
  std::vector<double> z(nlp.num_variables());
  nlp.InitialGuess(z.data());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < nlp.shape().num_stages; ++k) {
    for (int i = 0; i < kForceCoeffsPerStage; ++i) z[CentroidalNlp::ForceIndex(k, 0) + i] = 0.1 * (1.5 + u(*rng));
    for (int i = 0; i < kStateSize; ++i) z[CentroidalNlp::StateAfterStage(k) + i] += 0.3 * u(*rng);
  }
  return z;
}

// Randomises contact points, normals and tangents so that every Jacobian
// entry is exercised, including the terrain-normal pyramid.
NlpData RandomData(const NlpShape& shape, std::mt19937* rng) {
  NlpData d = MakeTrotProblem(shape, 0.3, 0.3, 0.2, 0.28, 0.2, rng);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& stage : d.contacts)
    for (ContactNode& c : stage) {
      c.p_W_foot += Eigen::Vector3d(u(*rng), u(*rng), u(*rng)) * 0.05;
      c.n_W = Eigen::Vector3d(0.3 * u(*rng), 0.3 * u(*rng), 1.0).normalized();
      c.t1_W = (Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(c.n_W) * c.n_W).normalized();
    }
  return d;
}

TEST(CentroidalNlpTest, GradientMatchesCentralDifferences) {
  const NlpShape shape;
  CentroidalNlp nlp(Go2LikeParams(), shape, CostWeights());
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    nlp.SetData(RandomData(shape, &rng));
    std::vector<double> z = RandomPoint(nlp, &rng);
    std::vector<double> grad(nlp.num_variables());
    nlp.CostGradient(z.data(), grad.data());
    const double h = 1e-6;
    for (int j = 0; j < nlp.num_variables(); ++j) {
      const double zj = z[j];
      z[j] = zj + h;
      const double fp = nlp.Cost(z.data());
      z[j] = zj - h;
      const double fm = nlp.Cost(z.data());
      z[j] = zj;
      const double fd = (fp - fm) / (2 * h);
      EXPECT_NEAR(grad[j], fd, 1e-5 * (1.0 + std::abs(fd))) << "seed " << seed << " variable " << j;
    }
  }
}

TEST(CentroidalNlpTest, CostTermsSumToCost) {
  const NlpShape shape;
  CentroidalNlp nlp(Go2LikeParams(), shape, CostWeights());
  std::mt19937 rng(11);
  nlp.SetData(RandomData(shape, &rng));
  const std::vector<double> z = RandomPoint(nlp, &rng);
  const std::vector<double> terms = nlp.CostTerms(z.data());
  ASSERT_EQ(terms.size(), CentroidalNlp::cost_term_names().size());
  double sum = 0.0;
  for (double t : terms) {
    EXPECT_GT(t, 0.0);
    sum += t;
  }
  EXPECT_NEAR(sum, nlp.Cost(z.data()), 1e-12 * sum);
}

TEST(CentroidalNlpTest, JacobianMatchesCentralDifferencesAndStaysInsidePattern) {
  const NlpShape shape{4, 0.02};  // short horizon: the dense FD matrix stays small
  CentroidalNlp nlp(Go2LikeParams(), shape, CostWeights());
  const int n = nlp.num_variables(), m = nlp.num_constraints(), nnz = nlp.jacobian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  nlp.JacobianStructure(rows.data(), cols.data());
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    nlp.SetData(RandomData(shape, &rng));
    std::vector<double> z = RandomPoint(nlp, &rng);
    std::vector<double> values(nnz);
    nlp.Jacobian(z.data(), values.data());
    Eigen::MatrixXd sparse = Eigen::MatrixXd::Zero(m, n);
    Eigen::MatrixXi declared = Eigen::MatrixXi::Zero(m, n);
    for (int e = 0; e < nnz; ++e) {
      sparse(rows[e], cols[e]) += values[e];
      declared(rows[e], cols[e]) += 1;
    }
    ASSERT_EQ(declared.maxCoeff(), 1) << "a structural entry is declared twice";

    const double h = 1e-6;
    std::vector<double> gp(m), gm(m);
    for (int j = 0; j < n; ++j) {
      const double zj = z[j];
      z[j] = zj + h;
      nlp.Constraints(z.data(), gp.data());
      z[j] = zj - h;
      nlp.Constraints(z.data(), gm.data());
      z[j] = zj;
      for (int i = 0; i < m; ++i) {
        const double fd = (gp[i] - gm[i]) / (2 * h);
        if (declared(i, j) == 0) {
          EXPECT_NEAR(fd, 0.0, 1e-8) << "seed " << seed << ": dependence outside the declared pattern at (" << i
                                     << ", " << j << ")";
        } else {
          EXPECT_NEAR(sparse(i, j), fd, 1e-6 * (1.0 + std::abs(fd))) << "seed " << seed << " (" << i << ", " << j << ")";
        }
      }
    }
  }
}

TEST(CentroidalNlpTest, SparsityPatternIsTheSameAtEveryPointAndSchedule) {
  const NlpShape shape;
  CentroidalNlp nlp(Go2LikeParams(), shape, CostWeights());
  const int nnz = nlp.jacobian_nonzeros();
  std::vector<int> rows0(nnz), cols0(nnz), h_rows0(nlp.hessian_nonzeros()), h_cols0(nlp.hessian_nonzeros());
  nlp.JacobianStructure(rows0.data(), cols0.data());
  nlp.HessianStructure(h_rows0.data(), h_cols0.data());
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    NlpData d = RandomData(shape, &rng);
    // Different contact schedules, including all-swing and all-stance stages.
    for (auto& stage : d.contacts)
      for (ContactNode& c : stage) c.in_stance = (rng() % 3) != 0;
    for (ContactNode& c : d.contacts[0]) c.in_stance = false;
    nlp.SetData(d);
    ASSERT_EQ(nlp.jacobian_nonzeros(), nnz);
    std::vector<int> rows(nnz), cols(nnz), h_rows(nlp.hessian_nonzeros()), h_cols(nlp.hessian_nonzeros());
    nlp.JacobianStructure(rows.data(), cols.data());
    nlp.HessianStructure(h_rows.data(), h_cols.data());
    EXPECT_EQ(rows, rows0);
    EXPECT_EQ(cols, cols0);
    EXPECT_EQ(h_rows, h_rows0);
    EXPECT_EQ(h_cols, h_cols0);
    // The Hessian is lower-triangular as Ipopt requires.
    for (std::size_t e = 0; e < h_rows.size(); ++e) EXPECT_GE(h_rows[e], h_cols[e]);
  }
}

TEST(CentroidalNlpTest, NonNegativeCoefficientsGiveForcesInsideThePyramid) {
  const NlpShape shape;
  CentroidalNlp nlp(Go2LikeParams(), shape, CostWeights());
  std::mt19937 rng(5);
  const NlpData d = RandomData(shape, &rng);
  nlp.SetData(d);
  const std::vector<double> z = RandomPoint(nlp, &rng);
  const double weight = Go2LikeParams().mass_kg * 9.81;
  for (int k = 0; k < shape.num_stages; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const ContactNode& c = d.contacts[k][leg];
      const Eigen::Vector3d f = nlp.ForceW(z.data(), k, leg);
      if (!c.in_stance) {
        EXPECT_EQ(f.norm(), 0.0) << "swing leg carries force";
        continue;
      }
      const double fn = f.dot(c.n_W);
      EXPECT_NEAR(fn, weight * Eigen::Map<const Eigen::Vector4d>(z.data() + CentroidalNlp::ForceIndex(k, leg)).sum(),
                  1e-9);
      EXPECT_LE(std::abs(f.dot(c.t1_W)), d.friction_coefficient * fn + 1e-9);
      EXPECT_LE(std::abs(f.dot(c.n_W.cross(c.t1_W))), d.friction_coefficient * fn + 1e-9);
    }
}

TEST(CentroidalNlpTest, CoefficientsForForceReproduceForcesInsideThePyramid) {
  const NlpShape shape;
  CentroidalNlp nlp(Go2LikeParams(), shape, CostWeights());
  std::mt19937 rng(9);
  NlpData d = RandomData(shape, &rng);
  for (auto& stage : d.contacts)
    for (ContactNode& c : stage) c.in_stance = true;
  nlp.SetData(d);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> z(nlp.num_variables(), 0.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int k = trial % shape.num_stages, leg = trial % kNumLegs;
    const ContactNode& c = d.contacts[k][leg];
    const double fn = 40.0 * (1.0 + u(rng));
    const double mu = d.friction_coefficient;
    // Anywhere inside the pyramid, up to its faces.
    const Eigen::Vector3d f = fn * c.n_W + 0.999 * mu * fn * (u(rng) * c.t1_W + u(rng) * c.n_W.cross(c.t1_W));
    const Eigen::Vector4d lambda = nlp.CoefficientsForForce(k, leg, f);
    EXPECT_TRUE((lambda.array() >= 0.0).all());
    Eigen::Map<Eigen::Vector4d>(z.data() + CentroidalNlp::ForceIndex(k, leg)) = lambda;
    EXPECT_LT((nlp.ForceW(z.data(), k, leg) - f).norm(), 1e-9);
  }
}

class SwingLegForcesTest : public ::testing::TestWithParam<SwingLegForces> {};

TEST_P(SwingLegForcesTest, SwingLegsCarryNoForceAndTheStructureIsTheSame) {
  const NlpShape shape;
  CentroidalNlp nlp(Go2LikeParams(), shape, CostWeights(), GetParam());
  CentroidalNlp reference(Go2LikeParams(), shape, CostWeights(), SwingLegForces::kZeroForceMap);
  std::mt19937 rng(2);
  const NlpData d = MakeTrotProblem(shape, 0.1, 0.2, 0.0, 0.28, 0.0, &rng);
  nlp.SetData(d);
  std::vector<double> xl(nlp.num_variables()), xu(nlp.num_variables()), gl(nlp.num_constraints()),
      gu(nlp.num_constraints());
  nlp.Bounds(xl.data(), xu.data(), gl.data(), gu.data());
  std::vector<double> z(nlp.num_variables(), 0.3);  // every coefficient positive
  int swing = 0, stance = 0;
  for (int k = 0; k < shape.num_stages; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool in_stance = d.contacts[k][leg].in_stance;
      (in_stance ? stance : swing)++;
      for (int e = 0; e < kEdgesPerLeg; ++e) {
        const int i = CentroidalNlp::ForceIndex(k, leg) + e;
        EXPECT_EQ(xl[i], 0.0);
        if (in_stance || GetParam() == SwingLegForces::kZeroForceMap) {
          EXPECT_GT(xu[i], 1e18);
        } else {
          EXPECT_EQ(xu[i], 0.0);
        }
      }
      if (!in_stance) {
        EXPECT_EQ(nlp.ForceW(z.data(), k, leg).norm(), 0.0);
      }
    }
  EXPECT_GT(swing, 0);
  EXPECT_GT(stance, 0);
  EXPECT_EQ(nlp.jacobian_nonzeros(), reference.jacobian_nonzeros());
}

INSTANTIATE_TEST_SUITE_P(BothTreatments, SwingLegForcesTest,
                         ::testing::Values(SwingLegForces::kZeroForceMap, SwingLegForces::kBoundedAtZero),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(CentroidalNlpTest, NamedSetsTileTheVariablesAndConstraintsExactly) {
  const CentroidalNlp nlp(Go2LikeParams(), NlpShape{}, CostWeights());
  const auto covers = [](const std::vector<NamedRange>& sets, int total) {
    std::vector<int> hits(total, 0);
    std::set<std::string> names;
    for (const NamedRange& r : sets) {
      names.insert(r.name);
      for (int i = r.begin; i < r.begin + r.size; ++i) hits[i]++;
    }
    EXPECT_EQ(names.size(), sets.size()) << "set names are unique";
    return std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; });
  };
  EXPECT_TRUE(covers(nlp.variable_sets(), nlp.num_variables()));
  EXPECT_TRUE(covers(nlp.constraint_sets(), nlp.num_constraints()));
  EXPECT_EQ(nlp.variable_sets().front().name, "force_coeffs[0]");
  EXPECT_EQ(nlp.constraint_sets().back().name, "normal_force_limit[11]");
}

TEST(CentroidalNlpTest, RejectsDataOfTheWrongHorizon) {
  CentroidalNlp nlp(Go2LikeParams(), NlpShape{12, 0.02}, CostWeights());
  std::mt19937 rng(1);
  const NlpData d = MakeTrotProblem(NlpShape{10, 0.02}, 0.0, 0.0, 0.0, 0.28, 0.0, &rng);
  EXPECT_THROW(nlp.SetData(d), InvariantError);
}

TEST(BlockSparsityTest, RejectsAWriteOfAnotherShape) {
  BlockSparsity s;
  const BlockSparsity::Handle dense = s.AddDense(0, 0, 2, 3);
  const BlockSparsity::Handle diag = s.AddDiagonal(2, 0, 3);
  std::vector<double> values(s.num_nonzeros());
  EXPECT_NO_THROW(s.Write(dense, Eigen::Matrix<double, 2, 3>::Ones(), values.data()));
  EXPECT_THROW(s.Write(dense, Eigen::Matrix<double, 3, 3>::Ones(), values.data()), InvariantError);
  EXPECT_THROW(s.Write(diag, Eigen::Matrix<double, 3, 3>::Ones(), values.data()), InvariantError);
  EXPECT_THROW(s.WriteDiagonal(dense, Eigen::Vector2d::Ones(), values.data()), InvariantError);
  EXPECT_THROW(s.Write(BlockSparsity::Handle{7}, Eigen::Matrix<double, 2, 3>::Ones(), values.data()),
               InvariantError);
}

}  // namespace
}  // namespace tracer::nmpc
