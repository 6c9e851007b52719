cmake_minimum_required(VERSION 3.22)
project(tracer VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Release is -O2, not CMake's -O3: the same results bit for bit (no fast-math,
# no FMA contraction on x86-64 without -march), a shorter build, and no
# measurable difference in the closed loop (docs/reliability.md, "Build").
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags of Release builds" FORCE)
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags of Release builds" FORCE)

# Output layout: build/bin (executables), build/lib (libraries),
# build/plugins (one .so per plugin; the registry's build-tree search path).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(TRACER_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)

option(TRACER_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TRACER_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; implies ASan + UBSan)" OFF)
option(TRACER_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wrestrict warnings inside libstdc++ for
  # `"literal" + std::string` (GCC bug 105651, fixed in 13), and at -O1/-O2
  # the same construct gives false -Warray-bounds (GCC bug 105329), and a
  # std::variant holding a std::string false -Wmaybe-uninitialized (GCC bug
  # 107138); all three point into libstdc++'s headers, not at this code.
  add_compile_options(-Wno-restrict -Wno-array-bounds -Wno-maybe-uninitialized)
endif()
if(TRACER_SANITIZE OR TRACER_FUZZ)
  # Any UBSan report fails the process (and so the test), like an ASan report.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12-14 report false -Wmaybe-uninitialized inside libstdc++'s <regex>
    # under -fsanitize=address (GCC bug 105616).
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
if(TRACER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRACER_FUZZ=ON needs clang: configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link -g)
endif()

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

# Git commit recorded with every experiment.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE TRACER_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(NOT TRACER_GIT_COMMIT)
  set(TRACER_GIT_COMMIT "unknown")
endif()

set(TRACER_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/tracer/plugins)
# Robot files shipped with tracer, found by name ("robot": "go2"; spec.h).
set(TRACER_INSTALL_ROBOT_DIR ${CMAKE_INSTALL_DATADIR}/tracer/robots)
install(DIRECTORY experiments/robots/ DESTINATION ${TRACER_INSTALL_ROBOT_DIR} FILES_MATCHING PATTERN "*.urdf")
include(cmake/TracerPch.cmake)
include(cmake/TracerPlugin.cmake)
include(cmake/EmbedText.cmake)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(analysis)
add_subdirectory(core/cli)

# What `./run.sh main` builds: the command, every plugin and the bench tool,
# and the libraries they link; not the tests (`./run.sh test` builds all).
get_property(_tracer_plugins GLOBAL PROPERTY TRACER_PLUGIN_TARGETS)
add_custom_target(tracer_main DEPENDS tracer tracer-bench-nmpc ${_tracer_plugins})

# Installed CMake package: headers and libraries a plugin builds against.
include(CMakePackageConfigHelpers)
install(TARGETS tracer_core tracer_model EXPORT tracerTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tracer)
foreach(dir common layers model)
  install(DIRECTORY core/${dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tracer/core FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES core/plugin/plugin_abi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tracer/core/plugin)
install(EXPORT tracerTargets NAMESPACE tracer:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tracer)
configure_package_config_file(cmake/tracerConfig.cmake.in ${CMAKE_BINARY_DIR}/tracerConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tracer
  PATH_VARS TRACER_INSTALL_PLUGIN_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/tracerConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/tracerConfig.cmake ${CMAKE_BINARY_DIR}/tracerConfigVersion.cmake
  cmake/TracerPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tracer)

if(TRACER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# Precompiled headers for every target defined above (cmake/TracerPch.cmake).
tracer_precompile_targets(${CMAKE_SOURCE_DIR})
