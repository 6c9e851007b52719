#pragma once
// Internal to the report's figures (fig_*.cc): shared drawing pieces on top
// of analysis/svg.h (axes, legends, marker shapes and dashes per condition)
// and the figure builders BuildFigures calls. Layout constants are in pixels
// (SVG user units); data are in their own units, mapped by LinearScale.

#include <set>
#include <string>
#include <vector>

#include "analysis/report/report.h"
#include "analysis/common/svg.h"

namespace tracer::analysis::fig {

inline constexpr const char* kInk = "#222222";
inline constexpr const char* kGrid = "#e3e3e3";
inline constexpr const char* kMuted = "#666666";

inline bool Finite(double v) { return std::isfinite(v); }

/// Decimals that print every tick of an evenly spaced list exactly.
int TickDecimals(const std::vector<double>& ticks);

/// An axis with ticks, tick labels, gridlines across the plot and a label
/// (none when empty).
/// Vertical: at the plot's left edge x = `at`, gridlines to x = `far`.
/// Horizontal: at the plot's bottom edge y = `at`, gridlines to y = `far`.
void Axis(svg::Writer& w, bool vertical, const svg::LinearScale& scale, const std::vector<double>& ticks, double at,
          double far, const std::string& label);

/// The figure's heading at (x, y).
void Title(svg::Writer& w, double x, double y, const std::string& text);

/// Marker shapes (ConditionPalette::Shape): colour is never the only cue.
std::string MarkerPath(int shape, double cx, double cy, double r);

/// One row of legend entries starting at (x, y); returns the x after the last.
enum class Swatch { kBox, kLine, kMarker };
double Legend(svg::Writer& w, double x, double y, const std::vector<std::string>& conditions,
              const ConditionPalette& palette, Swatch kind, const std::set<std::string>& hollow = {});

/// A quantity's name in the SVG label markup (svg.h): C̄_{M}.
std::string SvgLabel(const std::string& quantity);
std::string Capitalised(std::string s);
/// "p = 0.0039", or "p = 1.2e-05" below 0.0001.
std::string PValue(double p);

/// (a) Table I as grouped bars; (b)
/// the PCA scatter, pooled or centred per context; (c) per-context C̄ bars;
/// (d) the trajectories of one context.
Figure Table1Figure(const ReportData& d);
Figure PcaFigure(const ReportData& d, PcaCentring centring);
Figure CostBarsFigure(const ReportData& d);
Figure TrajectoryFigure(const ReportData& d, const std::string& context);

}  // namespace tracer::analysis::fig
