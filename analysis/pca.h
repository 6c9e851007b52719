#pragma once
// Strategy authority (paper IV-E): PCA of the per-(context, condition) mean
// Strategy actions, normalised to the policy's bounds, and the cosines
// between the objective-induced directions.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/table1.h"

namespace tracer::analysis {

/// PCA of the mean normalised actions (paper IV-E).
struct ActionBounds {
  Eigen::Vector3d lower{0.0, -0.5, 0.22};   ///< [v_x, ω_z, h_body] documented policy bounds
  Eigen::Vector3d upper{0.5, 0.5, 0.32};
};
struct PcaReport {
  std::vector<std::string> conditions;      ///< which conditions entered the PCA
  int n_points = 0;
  Eigen::Vector3d explained_ratio = Eigen::Vector3d::Zero();
  Eigen::Vector3d pc1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d components = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  /// Objective-induced directions d_i = mean over contexts of
  /// (normalised mean action under β^(i) − under β_bal), and their cosines.
  std::map<std::string, Eigen::Vector3d> directions;
  double cos_m_s = 0, cos_m_e = 0, cos_s_e = 0;
  /// Per (context, condition) normalised mean action and its PC scores.
  struct Point { std::string context, condition; Eigen::Vector3d action, scores; };
  std::vector<Point> points;
  /// Fixed's cells projected on the same components (not part of the fit).
  std::vector<Point> projected;
};
/// Normalises each action component to [−1, 1] over `bounds`.
Eigen::Vector3d NormalizeAction(const Eigen::Vector3d& a, const ActionBounds& bounds);
PcaReport ComputePca(const Table1& t, const ActionBounds& bounds = {});
std::string RenderPcaMarkdown(const PcaReport& p);
std::string RenderPcaJson(const PcaReport& p);

}  // namespace tracer::analysis
