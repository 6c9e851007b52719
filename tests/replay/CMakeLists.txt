# The replay page (analysis/replay): its HTML and JSON, and the page itself
# in headless Chromium, driven by replay_browser.mjs with playwright-core
# from the build tree's node_modules (skipped, loudly, when chromium is not
# installed).
tracer_add_test(replay_test
  SOURCES synthetic_replay.cc replay_page_test.cc replay_browser_test.cc
  LIBS tracer_replay tracer_core nlohmann_json::nlohmann_json)
target_compile_definitions(replay_test PRIVATE
  TRACER_NODE="${TRACER_NODE}"
  TRACER_REPLAY_NODE_MODULES="${CMAKE_BINARY_DIR}/analysis/replay/web/node_modules")

# `tracer replay` on a stored walk run with the CLI (and its page in
# Chromium, skipped without it).
tracer_add_test(replay_cli_test SOURCES replay_cli_test.cc LIBS tracer_replay_episode nlohmann_json::nlohmann_json)
target_compile_definitions(replay_cli_test PRIVATE
  TRACER_NODE="${TRACER_NODE}"
  TRACER_REPLAY_NODE_MODULES="${CMAKE_BINARY_DIR}/analysis/replay/web/node_modules")
add_dependencies(replay_cli_test tracer tracer_plugin_nmpc tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant)
