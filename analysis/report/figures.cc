// The report's figures: the list BuildFigures assembles from the builders
// in fig_*.cc (condition colours: analysis/common/palette.h).

#include <algorithm>
#include <set>

#include "analysis/common/figure_kit.h"

namespace tracer::analysis {

std::vector<Figure> BuildFigures(const ReportData& data) {
  std::vector<Figure> figs;
  if (data.table1_note.empty()) {  // without the Table I conditions there is no Table I and no PCA to draw
    figs.push_back(fig::Table1Figure(data));
    figs.push_back(fig::PcaFigure(data, PcaCentring::kPooled));
  }
  if (data.pca && data.pca->centred) figs.push_back(fig::PcaFigure(data, PcaCentring::kPerContext));
  figs.push_back(fig::CostBarsFigure(data));
  if (data.capability.IsSweep()) figs.push_back(BuildCapabilityFigure(data.capability));
  std::set<std::string> used;
  for (const std::string& ctx : data.table1.contexts) {
    Figure f = fig::TrajectoryFigure(data, ctx);
    // Names that differ only in characters SafeId replaces still get distinct files.
    const std::string base_id = f.id, base_file = f.file.substr(0, f.file.size() - 4);
    for (int i = 2; used.count(f.id); ++i) {
      f.id = base_id + "-" + std::to_string(i);
      f.file = base_file + "_" + std::to_string(i) + ".svg";
    }
    if (f.id != base_id) {
      // The SVG root and every inner id carry the figure id as prefix.
      std::string& s = f.svg;
      for (std::size_t pos = 0; (pos = s.find(base_id, pos)) != std::string::npos; pos += f.id.size())
        s.replace(pos, base_id.size(), f.id);
    }
    used.insert(f.id);
    figs.push_back(std::move(f));
  }
  return figs;
}

}  // namespace tracer::analysis
