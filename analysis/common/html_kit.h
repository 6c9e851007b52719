#pragma once
// Internal to the report's HTML pages (report_html.cc, capability_html.cc):
// the inline style sheet, the page frame, and the pieces every section uses.

#include <string>
#include <vector>

#include "analysis/report/report.h"

namespace tracer::analysis::html {

/// <!DOCTYPE html> … <body>: the head with the inline style sheet.
std::string PageStart(const std::string& title);
/// The footer and the closing tags.
std::string PageEnd(const std::string& tracer_version, const std::string& database_label);

/// A quantity's name as HTML (<sub> for the letter of C̄_i); an unknown name
/// is escaped text.
std::string QuantityHtml(const std::string& quantity);

/// The condition's colour swatch and its escaped name.
std::string Swatch(const std::string& condition, const ConditionPalette& palette);

/// <figure> with the inline SVG and its caption.
void FigureHtml(std::string& out, const Figure& f);

/// The figure of that id, or null.
const Figure* FindFigure(const std::vector<Figure>& figs, const std::string& id);

/// Sections (report_sections.cc): PCA, per-context cells, trajectories,
/// capability (with its figure when there is one).
void PcaSection(std::string& out, const ReportData& d, const std::vector<Figure>& figs);
void CostsSection(std::string& out, const ReportData& d, const std::vector<Figure>& figs);
void TrajectoriesSection(std::string& out, const std::vector<Figure>& figs);
void CapabilitySection(std::string& out, const CapabilityReport& r, const Figure* fig);
/// The Interaction layer's prediction error, per context and around patch
/// boundaries (with the figure), and the probe of z.
void InteractionSection(std::string& out, const InteractionReport& r);
/// PCA over every commanded component of Θ and each component's use.
void StrategySection(std::string& out, const StrategyAuthority& s);
/// Where a preference is lost: each lost outcome's interface and evidence.
void DiagnoseSection(std::string& out, const Diagnosis& d);
/// Links to the replay pages written beside the report (or why none were).
void ReplaysSection(std::string& out, const ReportData& d);

}  // namespace tracer::analysis::html
