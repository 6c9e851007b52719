# libFuzzer targets (docs/reliability.md, "Fuzzing"). The fuzzers are built
# only with -DTRACER_FUZZ=ON, which needs clang (the top-level CMakeLists.txt
# adds -fsanitize=fuzzer-no-link,address,undefined to everything). Without it
# the same targets are linked to a plain driver that replays the seed corpus
# once, as an ordinary test on any compiler.
set(_spec_seeds ${CMAKE_SOURCE_DIR}/experiments ${CMAKE_SOURCE_DIR}/tests/fixtures/specs
  ${CMAKE_CURRENT_SOURCE_DIR}/seeds/spec)
set(_policy_seeds ${CMAKE_SOURCE_DIR}/experiments/policies ${CMAKE_SOURCE_DIR}/tests/fixtures/policies
  ${CMAKE_CURRENT_SOURCE_DIR}/seeds/policy)
set(_urdf_seeds ${CMAKE_SOURCE_DIR}/experiments/robots ${CMAKE_SOURCE_DIR}/tests/fixtures/robots
  ${CMAKE_CURRENT_SOURCE_DIR}/seeds/urdf)
if(NOT TRACER_FUZZ)
  foreach(t spec_parser policy_parser urdf_reader)
    add_executable(fuzz_${t}_replay fuzz_${t}.cc replay_main.cc)
    target_compile_definitions(fuzz_${t}_replay PRIVATE TRACER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      TRACER_PLUGIN_DIR="${TRACER_PLUGIN_OUTPUT_DIR}")
  endforeach()
  target_link_libraries(fuzz_spec_parser_replay PRIVATE tracer_training)
  target_link_libraries(fuzz_policy_parser_replay PRIVATE tracer_learning)
  target_link_libraries(fuzz_urdf_reader_replay PRIVATE tracer_model)
  add_dependencies(fuzz_spec_parser_replay tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant
    tracer_plugin_policy tracer_plugin_identity tracer_plugin_joint_pd)
  add_test(NAME FuzzCorpusReplay.SpecParser COMMAND fuzz_spec_parser_replay ${_spec_seeds})
  add_test(NAME FuzzCorpusReplay.PolicyParser COMMAND fuzz_policy_parser_replay ${_policy_seeds})
  add_test(NAME FuzzCorpusReplay.UrdfReader COMMAND fuzz_urdf_reader_replay ${_urdf_seeds})
  return()
endif()

foreach(t spec_parser policy_parser urdf_reader)
  add_executable(fuzz_${t} fuzz_${t}.cc)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE TRACER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TRACER_PLUGIN_DIR="${TRACER_PLUGIN_OUTPUT_DIR}")
  set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
target_link_libraries(fuzz_spec_parser PRIVATE tracer_training)
target_link_libraries(fuzz_policy_parser PRIVATE tracer_learning)
target_link_libraries(fuzz_urdf_reader PRIVATE tracer_model)
# The plugins a shipped spec names (nmpc is left out: it is not needed to
# validate the seeds' structure and links Ipopt).
add_dependencies(fuzz_spec_parser tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant
  tracer_plugin_policy tracer_plugin_identity tracer_plugin_joint_pd)

# Seed corpora: the shipped specs and policies (read-only: libFuzzer writes
# new inputs into the first folder given, a scratch folder in the build tree).
string(REPLACE ";" " " _spec_seeds_txt "${_spec_seeds}")
string(REPLACE ";" " " _policy_seeds_txt "${_policy_seeds}")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/corpus/spec_parser ${CMAKE_BINARY_DIR}/fuzz/corpus/policy_parser
  ${CMAKE_BINARY_DIR}/fuzz/corpus/urdf_reader)
# Regression: every seed (and every input found so far) replays clean.
add_test(NAME fuzz_spec_parser_seeds COMMAND fuzz_spec_parser -runs=0 -detect_leaks=1 ${_spec_seeds})
add_test(NAME fuzz_policy_parser_seeds COMMAND fuzz_policy_parser -runs=0 -detect_leaks=1 ${_policy_seeds})
add_test(NAME fuzz_urdf_reader_seeds COMMAND fuzz_urdf_reader -runs=0 -detect_leaks=1 ${_urdf_seeds})
