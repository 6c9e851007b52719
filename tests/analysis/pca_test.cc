// PCA of the mean actions, pooled (the paper's) and centred per context,
// against closed forms on constructed cells.
#include "analysis/pca/pca.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.h"

namespace tracer::analysis {
namespace {

// The raw action whose normalised value is `n` (inverse of NormalizeAction).
Eigen::Vector3d Raw(const Eigen::Vector3d& n) {
  const ActionBounds b;
  return (b.lower.array() + (n.array() + 1.0) / 2.0 * (b.upper - b.lower).array()).matrix();
}

// Two contexts with the same objective-induced spread along v̂_x (motion
// +d, energy −d, balanced and stability 0) and context B shifted by L along
// ĥ_body: pooled, the shift dominates; centred per context, it is gone.
class PcaClosedFormTest : public ::testing::Test {
 protected:
  static constexpr double d = 0.2, L = 0.5;
  void SetUp() override {
    t_.contexts = {"A", "B"};
    for (const auto& [ctx, z] : {std::pair{"A", 0.0}, std::pair{"B", L}}) {
      auto put = [&, ctx = ctx, z = z](const char* k, double x) {
        CellMeans c;
        c.n_episodes = 1;
        c.n_goal = 1;
        c.mean_action = Raw({x, 0.0, z});
        t_.cells[ctx][k] = c;
      };
      put("balanced", 0.0);
      put("stability", 0.0);
      put("motion", d);
      put("energy", -d);
      put("fixed", 0.1);
    }
    // The conditions Table I found by role.
    t_.fixed = "fixed";
    t_.balanced = "balanced";
    for (const char* k : {"motion", "stability", "energy"}) {
      ObjectiveRow row;
      row.objective = k;
      row.condition = k;
      t_.rows.push_back(row);
    }
  }
  Table1 t_;
};

TEST_F(PcaClosedFormTest, PooledPcaSeesTheContextOffsetAsTheFirstComponent) {
  const PcaReport p = ComputePca(t_, PcaCentring::kPooled);
  EXPECT_EQ(p.n_points, 8);
  // Sums of squares about the mean: x 4 d², z 8 (L/2)² = 2 L².
  const double total = 4 * d * d + 2 * L * L;
  EXPECT_NEAR(p.explained_ratio(0), 2 * L * L / total, 1e-12);
  EXPECT_NEAR(p.explained_ratio(1), 4 * d * d / total, 1e-12);
  EXPECT_NEAR(p.explained_ratio(2), 0.0, 1e-12);
  EXPECT_NEAR((p.pc1 - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-9);  // sign: largest entry positive
  EXPECT_NEAR(p.mean(2), L / 2, 1e-12);
}

TEST_F(PcaClosedFormTest, CentredPerContextRemovesTheOffset) {
  const PcaReport p = ComputePca(t_, PcaCentring::kPerContext);
  EXPECT_EQ(p.centring, PcaCentring::kPerContext);
  EXPECT_EQ(p.n_points, 8);
  EXPECT_EQ(p.contexts, (std::vector<std::string>{"A", "B"}));
  EXPECT_NEAR(p.explained_ratio(0), 1.0, 1e-12);
  EXPECT_NEAR(p.explained_ratio(1), 0.0, 1e-12);
  EXPECT_NEAR((p.pc1 - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-9);
  // Every point is its within-context deviation: B's motion is (d, 0, 0), not (d, 0, L).
  for (const auto& pt : p.points) EXPECT_NEAR(pt.action(2), 0.0, 1e-12) << pt.context << "/" << pt.condition;
  // Fixed is centred on its context's anchor mean, then projected.
  ASSERT_EQ(p.projected.size(), 2u);
  for (const auto& pt : p.projected) EXPECT_NEAR(pt.scores(0), 0.1, 1e-9);
}

TEST_F(PcaClosedFormTest, DirectionsAndCosinesAreTheSameInBothFits) {
  const PcaAnalysis a = ComputePcaAnalysis(t_);
  ASSERT_TRUE(a.centred.has_value());
  for (const char* k : {"motion", "stability", "energy"})
    EXPECT_NEAR((a.pooled.directions.at(k) - a.centred->directions.at(k)).norm(), 0.0, 1e-12) << k;
  EXPECT_NEAR((a.pooled.directions.at("motion") - Eigen::Vector3d(d, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(a.pooled.cos_m_e, -1.0, 1e-12);
  EXPECT_EQ(a.pooled.cos_m_s, 0.0);  // stability's direction is zero
}

TEST_F(PcaClosedFormTest, CentringNeedsAContextWithAllFourAnchors) {
  t_.cells["A"].erase("energy");
  t_.cells["B"].erase("motion");
  EXPECT_NO_THROW(ComputePca(t_, PcaCentring::kPooled));  // 6 points
  EXPECT_THROW(ComputePca(t_, PcaCentring::kPerContext), InputError);
  const PcaAnalysis a = ComputePcaAnalysis(t_);
  EXPECT_FALSE(a.centred.has_value());
  EXPECT_NE(a.centred_note.find("all four anchors"), std::string::npos) << a.centred_note;
  EXPECT_NE(RenderPcaMarkdown(a).find("Centred per context: not computed"), std::string::npos);
}

TEST_F(PcaClosedFormTest, OnlyContextsWithEveryAnchorAreCentred) {
  t_.contexts.push_back("C");
  t_.cells["C"]["balanced"].n_episodes = 1;  // one anchor only: pooled uses it, centred does not
  t_.cells["C"]["balanced"].mean_action = Raw({0.9, 0.9, 0.9});
  EXPECT_EQ(ComputePca(t_, PcaCentring::kPooled).n_points, 9);
  const PcaReport c = ComputePca(t_, PcaCentring::kPerContext);
  EXPECT_EQ(c.n_points, 8);
  EXPECT_NEAR(c.explained_ratio(0), 1.0, 1e-12);
}

}  // namespace
}  // namespace tracer::analysis
