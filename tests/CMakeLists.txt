# Test code is compiled at -O1: the code under test is in the libraries
# (Release flags); a test's own code is assertions and fixtures, and -O1
# roughly halves the time to compile it. The tests' precompiled header host
# (cmake/TracerPch.cmake) gets the same flags.
function(tracer_test_compile_options target)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

# Tests mirror core/ and plugins/. Each subfolder with a CMakeLists.txt adds
# its own gtest executables via tracer_add_test().
# ENV: environment of every test of the executable (VAR=value;...).
function(tracer_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ENV" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  tracer_test_compile_options(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TRACER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TRACER_BINARY_DIR="${CMAKE_BINARY_DIR}"
    TRACER_PLUGIN_DIR="${TRACER_PLUGIN_OUTPUT_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(T_ENV)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "${T_ENV}")
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# TRACER_SKIP_TEST_DIRS (a ;-list of folder names) leaves folders out, for
# working on one part of the tree while another is half-written.
set(TRACER_SKIP_TEST_DIRS "" CACHE STRING "test folders to leave out of the build")
file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${_test_dirs})
  get_filename_component(_name ${d} NAME)
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt AND NOT _name IN_LIST TRACER_SKIP_TEST_DIRS)
    add_subdirectory(${d})
  endif()
endforeach()
