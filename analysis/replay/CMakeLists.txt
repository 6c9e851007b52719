# tracer_replay: the offline replay page of one episode (docs/replay.md).
# The web app in web/ is bundled at build time: `npm ci` installs the
# packages pinned by web/package-lock.json into the build tree (never into
# the source tree), esbuild (one of them) bundles web/src and web/style.css,
# and build.mjs writes the bundle out as C++ source, so `tracer` carries the
# page and needs no file at run time.

find_program(TRACER_NODE NAMES node nodejs)
find_program(TRACER_NPM NAMES npm)
if(NOT TRACER_NODE OR NOT TRACER_NPM)
  message(FATAL_ERROR
    "analysis/replay needs Node.js and npm at build time (they bundle three.js, urdf-loader and uPlot "
    "into the replay page). Install the Debian packages: nodejs npm "
    "(./install_deps.sh installs them), or point TRACER_NODE / TRACER_NPM at the programs.")
endif()
execute_process(COMMAND ${TRACER_NODE} --version OUTPUT_VARIABLE _node_version
  OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _node_rc)
string(REGEX MATCH "^v([0-9]+)" _node_major "${_node_version}")
if(NOT _node_rc EQUAL 0 OR NOT CMAKE_MATCH_1 OR CMAKE_MATCH_1 LESS 18)
  message(FATAL_ERROR "analysis/replay needs Node.js 18 or newer (esbuild 0.28); ${TRACER_NODE} is '${_node_version}'. "
    "Install the Debian packages: nodejs npm (./install_deps.sh).")
endif()

set(_web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(_web_bin ${CMAKE_CURRENT_BINARY_DIR}/web)
set(_bundle_cc ${CMAKE_BINARY_DIR}/generated/analysis/replay/replay_bundle.cc)
file(MAKE_DIRECTORY ${_web_bin})

# 1. npm ci into build/…/web/node_modules, again whenever the manifest or
# the lockfile changes (or node_modules, which holds the stamp, is gone). --ignore-scripts: no package runs code at install
# (esbuild's binary comes as its platform package, which needs none).
# playwright-core (a dev dependency, no browser download) drives Debian's
# chromium in tests/replay; the bundle does not contain it.
add_custom_command(
  OUTPUT ${_web_bin}/node_modules/.tracer-npm-ci.stamp
  COMMAND ${CMAKE_COMMAND} -E copy ${_web}/package.json ${_web}/package-lock.json ${_web_bin}
  COMMAND ${CMAKE_COMMAND} -E env npm_config_update_notifier=false npm_config_fund=false npm_config_audit=false
          ${TRACER_NPM} ci --ignore-scripts --prefer-offline --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${_web_bin}/node_modules/.tracer-npm-ci.stamp
  WORKING_DIRECTORY ${_web_bin}
  DEPENDS ${_web}/package.json ${_web}/package-lock.json
  COMMENT "replay: npm ci (three, urdf-loader, uplot, esbuild, playwright-core as pinned by package-lock.json)"
  VERBATIM)

# 2. esbuild bundle -> generated C++ source; again whenever a web source,
# the template, the stylesheet, build.mjs or the installed packages change.
file(GLOB _web_sources CONFIGURE_DEPENDS ${_web}/src/*.js ${_web}/src/*.html ${_web}/*.css)
add_custom_command(
  OUTPUT ${_bundle_cc} ${_web_bin}/dist/replay.js ${_web_bin}/dist/replay.css
  COMMAND ${TRACER_NODE} ${_web}/build.mjs --modules ${_web_bin}/node_modules --out ${_web_bin}/dist --cc ${_bundle_cc}
  WORKING_DIRECTORY ${_web_bin}
  DEPENDS ${_web}/build.mjs ${_web_sources} ${_web_bin}/node_modules/.tracer-npm-ci.stamp
  COMMENT "replay: esbuild bundle of analysis/replay/web"
  VERBATIM)

add_library(tracer_replay STATIC replay_page.cc ${_bundle_cc})
add_library(tracer::replay ALIAS tracer_replay)
target_link_libraries(tracer_replay PUBLIC tracer_core PRIVATE tracer_svg nlohmann_json::nlohmann_json)

# A stored episode re-simulated into a page (`tracer replay`, the report's
# replay links): above the experiment engine and the analysis, which it
# joins; the page writer itself stays free of both.
add_library(tracer_replay_episode STATIC replay_episode.cc)
target_link_libraries(tracer_replay_episode PUBLIC tracer_replay tracer_analysis
  PRIVATE tracer_experiment tracer_sim tracer_store fmt::fmt)
