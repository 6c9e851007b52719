#pragma once
// `tracer report interaction`: how well an Interaction layer predicts the
// robot's response (docs/interaction.md). From the stored signals:
//  - the mean normalised prediction error per condition and per context,
//    and for the first condition against each other the count of contexts
//    where it is lower (exact sign test) with the mean difference, its
//    cluster-bootstrap interval and the Wilcoxon test;
//  - the mean |r̂ − r| per response component, and the error per family;
//  - around patch boundaries (a strip's x_from_m or x_to_m crossed by the
//    base), the mean error against the time since the crossing, per
//    condition: the spike and its decay;
//  - a linear probe from z to the hidden ground and load (friction under
//    the base, compliance 1/k, payload): R² with leave-one-context-out
//    ridge fits, so each context's z is judged by a probe that never saw it.

#include <map>
#include <string>
#include <vector>

#include "analysis/common/palette.h"
#include "analysis/common/cells.h"
#include "analysis/common/experiment.h"
#include "analysis/common/inference.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

struct InteractionContextRow {
  std::string context;
  std::map<std::string, double> mean_error;  ///< by condition
};

struct BoundaryCurve {
  std::string condition;
  std::vector<double> t_s;         ///< bin centres, time since the crossing
  std::vector<double> mean_error;  ///< NaN where a bin is empty
  std::vector<int> n;
};

struct ProbeResult {
  std::string property, unit;
  double r2 = 0.0;
  std::size_t rows = 0;
  int contexts_varying = 0;  ///< contexts where the property differs from the most common value
};

/// The first condition against one other (a baseline), over the contexts
/// where both predict.
struct BaselineComparison {
  std::string baseline;
  int lower = 0, higher = 0, ties = 0;  ///< contexts where the first's mean error is lower / higher / equal
  double sign_p = 1.0;
  std::vector<double> differences;      ///< per context, first − baseline
  PairedComparison first_minus_baseline;
};

/// Mean |r̂ − r| per response component (in its unit), per condition: where
/// a model's error comes from.
struct ComponentErrors {
  std::vector<std::string> components;  ///< Response::kNames
  std::map<std::string, std::vector<double>> by_condition;
};

/// The mean over a family's contexts of each condition's context mean
/// error (families as DeriveDifficulty names them).
struct FamilyRow {
  std::string family;
  int contexts = 0;
  std::map<std::string, double> mean_error;
};

struct InteractionReport {
  ExperimentSummary experiment;
  std::vector<std::string> conditions;  ///< that predict, in spec order
  ConditionPalette palette;             ///< how each condition is drawn
  std::map<std::string, double> mean_error;
  std::vector<InteractionContextRow> contexts;
  /// The first condition against every other, in spec order: per-context
  /// differences of the mean error (negative: the first predicts better)
  /// and their statistics — mean difference, 95 % cluster-bootstrap
  /// interval over contexts, Wilcoxon p, effect size (each a family of one
  /// test, so holm_p = wilcoxon_p).
  std::vector<BaselineComparison> against;
  ComponentErrors component_errors;
  std::vector<FamilyRow> families;
  int boundaries = 0;  ///< patch boundaries crossed, summed over episodes of the first condition
  std::vector<BoundaryCurve> boundary;
  std::string probe_condition;  ///< the condition whose z is probed (the first with a non-empty z)
  std::vector<ProbeResult> probes;
};

/// The study gives the contexts (their stored specs) and Δt_HL; the store
/// the decisions' signals.
InteractionReport ComputeInteraction(ResultStore& store, const Study& study);
std::string RenderInteractionMarkdown(const InteractionReport& r);
std::string RenderInteractionJson(const InteractionReport& r);
/// The boundary figure (SVG): mean error against time since a crossing.
std::string RenderBoundaryFigure(const InteractionReport& r);

}  // namespace tracer::analysis
