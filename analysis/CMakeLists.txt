# tracer_analysis: Table I, sign tests and PCA, reading only the database
# views through the store. Every query is a file in analysis/sql/, compiled
# in as a std::string_view constant (sql::k_<file>_sql) by tracer_embed_text,
# so the report runs exactly the SQL a researcher runs in sqlite3.
file(GLOB TRACER_ANALYSIS_SQL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sql/*.sql)
tracer_embed_text(HEADER ${CMAKE_BINARY_DIR}/generated/analysis/sql_sources.h
  NAMESPACE tracer::analysis::sql FILES ${TRACER_ANALYSIS_SQL})

# report*.cc/fig_*.cc/svg.cc: `tracer report all`, the HTML page and its SVG
# figures (our own small writer, svg.h). Rebuilding each context's terrain
# for the trajectory plots needs the spec visitor (core/experiment/
# json_params.h) and the terrain model, hence the extra private links.
# svg.cc on its own: the replay page (analysis/replay) escapes with it too.
add_library(tracer_svg STATIC svg.cc)
target_include_directories(tracer_svg PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tracer_svg PRIVATE tracer_core fmt::fmt)

add_library(tracer_analysis STATIC
  rows.cc text.cc experiment.cc cells.cc compare.cc stats.cc table1.cc pca.cc context_spec.cc capability.cc interaction.cc strategy.cc diagnose.cc calibration.cc
  figure_kit.cc fig_table1.cc fig_pca.cc fig_costs.cc fig_trajectory.cc fig_capability.cc figures.cc
  html_kit.cc report_data.cc report_html.cc report_sections.cc report.cc commands.cc)
add_library(tracer::analysis ALIAS tracer_analysis)
target_include_directories(tracer_analysis PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tracer_analysis PUBLIC tracer_core tracer_store tracer_model
  nlohmann_json::nlohmann_json tracer_svg PRIVATE tracer_experiment tracer_learning tracer_calibration_fit fmt::fmt)
add_subdirectory(replay)
