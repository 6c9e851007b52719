# tracer_analysis: one folder per report (its SQL, computation and
# rendering) and common/ for what they share, reading only the database
# views through the store. Every query is a file in a folder's sql/,
# compiled in as a std::string_view constant (sql::k_<file>_sql) by
# tracer_embed_text, so the report runs exactly the SQL a researcher runs in
# sqlite3.
file(GLOB TRACER_ANALYSIS_SQL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/sql/*.sql)
tracer_embed_text(HEADER ${CMAKE_BINARY_DIR}/generated/analysis/sql_sources.h
  NAMESPACE tracer::analysis::sql FILES ${TRACER_ANALYSIS_SQL})

# report*.cc/fig_*.cc/svg.cc: `tracer report all`, the HTML page and its SVG
# figures (our own small writer, svg.h). Rebuilding each context's terrain
# for the trajectory plots needs the spec visitor (core/experiment/
# json_params.h) and the terrain model, hence the extra private links.
# svg.cc on its own: the replay page (analysis/replay) escapes with it too.
add_library(tracer_svg STATIC common/svg.cc)
target_include_directories(tracer_svg PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tracer_svg PRIVATE tracer_core fmt::fmt)

add_library(tracer_analysis STATIC
  common/rows.cc common/text.cc common/experiment.cc common/cells.cc common/stats.cc common/inference.cc common/stored_run.cc
  common/context_spec.cc common/palette.cc common/figure_kit.cc common/html_kit.cc
  table1/table1.cc table1/fig_table1.cc compare/compare.cc compare/join.cc pca/pca.cc pca/fig_pca.cc
  capability/capability.cc capability/fig_capability.cc interaction/interaction.cc strategy/strategy.cc strategy/seed_spread.cc strategy/training_curves.cc
  diagnose/diagnose.cc diagnose/rule_thresholds.cc diagnose/interventional.cc calibration/calibration.cc calibration/sweep_evaluation.cc
  report/figures.cc report/fig_costs.cc report/fig_trajectory.cc report/report_data.cc report/report_html.cc
  report/report_sections.cc report/report.cc
  commands.cc)
add_library(tracer::analysis ALIAS tracer_analysis)
target_include_directories(tracer_analysis PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tracer_analysis PUBLIC tracer_core tracer_store tracer_model
  nlohmann_json::nlohmann_json tracer_svg PRIVATE tracer_experiment tracer_learning tracer_calibration_fit fmt::fmt)
add_subdirectory(replay)
