# tracer_analysis: Table I, sign tests and PCA, reading only the database
# views through the store. The SQL lives in analysis/sql/ and is compiled in.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sql/episode_means.sql SQL_EPISODE_MEANS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sql/context_condition_means.sql SQL_CONTEXT_CONDITION_MEANS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sql/table1_counts.sql SQL_TABLE1_COUNTS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sql/trajectories.sql SQL_TRAJECTORIES)
configure_file(sql_sources.h.in ${CMAKE_BINARY_DIR}/generated/analysis/sql_sources.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  sql/episode_means.sql sql/context_condition_means.sql sql/table1_counts.sql sql/trajectories.sql)

# report.cc/figures.cc/svg.cc: `tracer report all`, the HTML page and its SVG
# figures (our own small writer, svg.h). Rebuilding each context's terrain
# for the trajectory plots needs the spec visitor (core/experiment/
# json_params.h) and the terrain model, hence the extra private links.
add_library(tracer_analysis STATIC stats.cc table1.cc svg.cc figures.cc report.cc)
add_library(tracer::analysis ALIAS tracer_analysis)
target_include_directories(tracer_analysis PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tracer_analysis PUBLIC tracer_core tracer_store tracer_model
  PRIVATE tracer_experiment fmt::fmt nlohmann_json::nlohmann_json)
add_subdirectory(replay)
