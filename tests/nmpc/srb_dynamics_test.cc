#include "plugins/execution/nmpc/srb_dynamics.h"

#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "srb_test_problems.h"

namespace tracer::nmpc {
namespace {

struct Point {
  State x;
  std::array<Eigen::Vector3d, kNumLegs> f, p;
};

Point RandomPoint(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Point pt;
  for (int i = 0; i < kStateSize; ++i) pt.x(i) = u(*rng);
  pt.x(StateIndex::kRpy + 1) *= 0.6;  // stay away from the pitch singularity at ±π/2
  for (int leg = 0; leg < kNumLegs; ++leg) {
    pt.f[leg] = Eigen::Vector3d(u(*rng), u(*rng), 1.0 + u(*rng)) * 40.0;
    pt.p[leg] = Eigen::Vector3d(u(*rng), u(*rng), u(*rng) * 0.1);
  }
  return pt;
}

TEST(SrbDynamicsTest, RotationAndEulerAnglesRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d rpy(u(rng), u(rng), 2.0 * u(rng));
    const Eigen::Matrix3d R = RotationFromRpy(rpy);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_LT((RpyFromRotation(R) - rpy).norm(), 1e-9);
    const Eigen::Matrix3d expected = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    EXPECT_LT((R - expected).norm(), 1e-12);
  }
}

TEST(SrbDynamicsTest, EulerRateMatrixInvertsBodyRateMap) {
  // ω_B = Rᵀ d/dt(R) as a vector; check T by differentiating R numerically.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d rpy(u(rng), 0.8 * u(rng), u(rng));
    const Eigen::Vector3d w(u(rng), u(rng), u(rng));
    const double h = 1e-6;
    const Eigen::Vector3d rate = EulerRateMatrix(rpy) * w;
    const Eigen::Matrix3d dR = (RotationFromRpy(rpy + h * rate) - RotationFromRpy(rpy - h * rate)) / (2 * h);
    const Eigen::Matrix3d W = RotationFromRpy(rpy).transpose() * dR;
    EXPECT_NEAR(W(2, 1), w.x(), 1e-7);
    EXPECT_NEAR(W(0, 2), w.y(), 1e-7);
    EXPECT_NEAR(W(1, 0), w.z(), 1e-7);
  }
}

TEST(SrbDynamicsTest, JacobiansMatchCentralDifferencesAtSeededRandomPoints) {
  const SrbDynamics dyn(testing::Go2LikeParams());
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    const Point pt = RandomPoint(&rng);
    State xdot;
    StateJacobian A;
    std::array<Eigen::Matrix<double, kStateSize, 3>, kNumLegs> B;
    dyn.Linearize(pt.x, pt.f, pt.p, &xdot, &A, &B);
    EXPECT_LT((xdot - dyn.Derivative(pt.x, pt.f, pt.p)).norm(), 1e-12);

    const double h = 1e-6;
    for (int j = 0; j < kStateSize; ++j) {
      State xp = pt.x, xm = pt.x;
      xp(j) += h;
      xm(j) -= h;
      const State fd = (dyn.Derivative(xp, pt.f, pt.p) - dyn.Derivative(xm, pt.f, pt.p)) / (2 * h);
      for (int i = 0; i < kStateSize; ++i)
        EXPECT_NEAR(A(i, j), fd(i), 1e-6 * (1.0 + std::abs(fd(i)))) << "seed " << seed << " d x" << i << "/d x" << j;
    }
    for (int leg = 0; leg < kNumLegs; ++leg)
      for (int j = 0; j < 3; ++j) {
        auto fp = pt.f, fm = pt.f;
        fp[leg](j) += h;
        fm[leg](j) -= h;
        const State fd = (dyn.Derivative(pt.x, fp, pt.p) - dyn.Derivative(pt.x, fm, pt.p)) / (2 * h);
        for (int i = 0; i < kStateSize; ++i)
          EXPECT_NEAR(B[leg](i, j), fd(i), 1e-6 * (1.0 + std::abs(fd(i))))
              << "seed " << seed << " leg " << leg << " d x" << i << "/d f" << j;
      }
  }
}

TEST(SrbDynamicsTest, StaticSupportGivesZeroAcceleration) {
  const SrbParams params = testing::Go2LikeParams();
  const SrbDynamics dyn(params);
  State x = State::Zero();
  x(StateIndex::kPos + 2) = 0.28;
  std::array<Eigen::Vector3d, kNumLegs> f, p;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    f[leg] = Eigen::Vector3d(0, 0, params.mass_kg * 9.81 / 4);
    p[leg] = testing::NominalFoot_B(leg, 0.0);  // symmetric about the CoM
  }
  EXPECT_LT(dyn.Derivative(x, f, p).norm(), 1e-12);
}

}  // namespace
}  // namespace tracer::nmpc
