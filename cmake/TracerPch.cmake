# Precompiled headers for the whole tree (option TRACER_PCH, on by default).
#
# nlohmann/json, Eigen, fmt and GoogleTest are parsed by most translation
# units; compiling them once per kind of target and reusing the result
# (REUSE_FROM) takes most of the build's time away. A PCH is only valid for
# translation units compiled with the same flags, so there is one host per
# kind: static/shared libraries (-fPIC), plugins (-fPIC, hidden visibility),
# executables (-fPIE) and test executables (-fPIE, + gtest). -Winvalid-pch
# makes a PCH that GCC refuses visible instead of silently slow.
option(TRACER_PCH "Precompile the heavy third-party headers (json, Eigen, fmt, gtest)" ON)

set(_pch_dir ${CMAKE_CURRENT_LIST_DIR}/pch)

# Included before the first target: these reach every target of the tree.
if(TRACER_PCH AND NOT TRACER_FUZZ)
  add_compile_options(-Winvalid-pch)
  # fmt::fmt (Debian's shared libfmt) defines FMT_SHARED for the targets that
  # link it; the PCH holds fmt's headers for every target, so every target
  # gets the same definition (harmless where fmt is not used).
  add_compile_definitions(FMT_SHARED)
endif()

# Applies the matching precompiled header to every C++ target defined under
# the directories given (recursively). Call once, after every target exists
# (include this file before the first target).
function(tracer_precompile_targets)
  if(NOT TRACER_PCH OR TRACER_FUZZ)
    return()
  endif()
  set(_deps Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt)

  add_library(tracer_pch_lib STATIC ${_pch_dir}/pch_host.cc)
  # STATIC, not MODULE: a module would define tracer_pch_plugin_EXPORTS,
  # which the plugins do not, and GCC would refuse the PCH.
  add_library(tracer_pch_plugin STATIC ${_pch_dir}/pch_host.cc)
  set_target_properties(tracer_pch_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  add_executable(tracer_pch_exe ${_pch_dir}/pch_host_main.cc)
  foreach(t tracer_pch_lib tracer_pch_plugin tracer_pch_exe)
    target_link_libraries(${t} PRIVATE ${_deps})
    target_precompile_headers(${t} PRIVATE ${_pch_dir}/tracer_pch.h)
  endforeach()
  if(TARGET GTest::gtest)
    add_executable(tracer_pch_test ${_pch_dir}/pch_host_main.cc)
    target_link_libraries(tracer_pch_test PRIVATE ${_deps} GTest::gtest)
    tracer_test_compile_options(tracer_pch_test)
    target_precompile_headers(tracer_pch_test PRIVATE ${_pch_dir}/tracer_test_pch.h)
  endif()

  set(_dirs ${ARGN})
  while(_dirs)
    list(POP_FRONT _dirs _dir)
    get_property(_sub DIRECTORY ${_dir} PROPERTY SUBDIRECTORIES)
    list(APPEND _dirs ${_sub})
    get_property(_targets DIRECTORY ${_dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t ${_targets})
      if(t MATCHES "^tracer_pch_")
        continue()
      endif()
      get_target_property(_type ${t} TYPE)
      get_target_property(_sources ${t} SOURCES)
      if(NOT _sources OR NOT _sources MATCHES "\\.cc(;|$)")
        continue()
      endif()
      get_target_property(_visibility ${t} CXX_VISIBILITY_PRESET)
      get_target_property(_inlines ${t} VISIBILITY_INLINES_HIDDEN)
      if(_sources MATCHES "\\.c(;|$)")
        continue()  # the PCH is C++
      endif()
      get_target_property(_links ${t} LINK_LIBRARIES)
      if(t STREQUAL "tracer")
        # The command line: every command's file parses CLI11 (header-only);
        # its own PCH, built once, instead of the executables' host.
        target_precompile_headers(${t} PRIVATE ${_pch_dir}/tracer_cli_pch.h)
      elseif(_type STREQUAL "EXECUTABLE")
        if(TARGET tracer_pch_test AND _links MATCHES "GTest::")
          target_precompile_headers(${t} REUSE_FROM tracer_pch_test)
        else()
          target_precompile_headers(${t} REUSE_FROM tracer_pch_exe)
        endif()
      elseif(_type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
        if(_visibility STREQUAL "hidden" AND _inlines)
          target_precompile_headers(${t} REUSE_FROM tracer_pch_plugin)
        elseif(_visibility STREQUAL "hidden")
          continue()  # other flags than any host's: small targets, no PCH
        else()
          target_precompile_headers(${t} REUSE_FROM tracer_pch_lib)
        endif()
      endif()
    endforeach()
  endwhile()
endfunction()
