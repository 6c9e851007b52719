#pragma once
// Strategy authority (paper IV-E): PCA of the per-(context, condition) mean
// Strategy actions, normalised to the policy's bounds, and the cosines
// between the objective-induced directions.
//
// Two fits of the same points. Pooled, as the paper does it: every point
// about the grand mean. Centred per context: each context's mean over the
// four anchors is subtracted first, so differences between contexts (a
// rougher terrain slowing every condition alike) cannot pass for variation
// the objectives induce. The directions d_i and their cosines are the same
// in both (they are differences within a context).

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/table1/table1.h"

namespace tracer::analysis {

/// The bounds actions are normalised over: those the Balanced condition's
/// Strategy commands (PcaBounds), else the paper's 3-D action space.
struct ActionBounds {
  Eigen::Vector3d lower{0.0, -0.5, 0.22};   ///< [v_x, ω_z, h_body]
  Eigen::Vector3d upper{0.5, 0.5, 0.32};
};

enum class PcaCentring {
  kPooled,      ///< the paper's: every point about the grand mean
  kPerContext,  ///< each context's anchor mean subtracted first
};

struct PcaReport {
  PcaCentring centring = PcaCentring::kPooled;
  ActionBounds bounds;                      ///< what the actions were normalised over
  std::vector<std::string> conditions;      ///< which conditions entered the PCA (Balanced first, then the anchors)
  std::string fixed;                        ///< the Fixed condition, projected (not fitted)
  std::map<std::string, std::string> condition_of;  ///< objective (motion, ...) → its anchor condition
  std::vector<std::string> contexts;        ///< which contexts did
  int n_points = 0;
  Eigen::Vector3d explained_ratio = Eigen::Vector3d::Zero();
  /// 95 % cluster-bootstrap interval of explained_ratio(0), contexts
  /// resampled whole (BootstrapPc1ShareCi95): how much PC1's share depends on
  /// which contexts the study drew.
  std::array<double, 2> pc1_share_ci95{};
  Eigen::Vector3d pc1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d components = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  /// Objective-induced directions d_i = mean over contexts of
  /// (normalised mean action under β^(i) − under β_bal), and their cosines.
  std::map<std::string, Eigen::Vector3d> directions;
  double cos_m_s = 0, cos_m_e = 0, cos_s_e = 0;
  /// Per (context, condition) normalised mean action as it entered the fit
  /// (centred per context for kPerContext) and its PC scores.
  struct Point { std::string context, condition; Eigen::Vector3d action, scores; };
  std::vector<Point> points;
  /// Fixed's cells, centred the same way and projected on the same
  /// components (not part of the fit).
  std::vector<Point> projected;
};

/// The Balanced condition's stored bounds of [v_x, ω_z, h_body]
/// (Table1::theta_bounds), each component the paper's default where absent.
ActionBounds PcaBounds(const Table1& t);

/// Normalises each action component to [−1, 1] over `bounds`.
Eigen::Vector3d NormalizeAction(const Eigen::Vector3d& a, const ActionBounds& bounds);

/// PCA of the four anchors' mean actions. kPooled uses every (context,
/// anchor) cell with a completed episode; kPerContext only the contexts where
/// all four anchors have one (so every context is centred on the same
/// conditions). Throws InputError with fewer than two points.
PcaReport ComputePca(const Table1& t, PcaCentring centring = PcaCentring::kPooled, const ActionBounds& bounds = {});

/// Both fits; the centred one is absent (with the reason) when it cannot be
/// computed.
struct PcaAnalysis {
  PcaReport pooled;
  std::optional<PcaReport> centred;
  std::string centred_note;
};
/// Both fits over PcaBounds(t).
PcaAnalysis ComputePcaAnalysis(const Table1& t);

std::string RenderPcaMarkdown(const PcaAnalysis& p);
std::string RenderPcaJson(const PcaAnalysis& p);

}  // namespace tracer::analysis
