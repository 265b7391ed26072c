# Build settings that make builds faster without changing a line of code
# (docs/building.md has the measurements):
#   VAM_USE_CCACHE           compile through ccache when it is installed (default ON);
#   VAM_PRECOMPILED_HEADERS  precompile the heavy third-party headers per target
#                            (Catch2, CLI11, nlohmann/json, Eigen, OMPL, pybind11;
#                            default ON);
#   VAM_UNITY_BUILD          compile each target's sources in batches of
#                            VAM_UNITY_BUILD_BATCH_SIZE, so that the headers they share
#                            are parsed once per batch (default ON).
# All are settings of the top-level project only; a project that adds vam with
# add_subdirectory() keeps its own.

option(VAM_USE_CCACHE "Compile through ccache when it is installed" ON)
option(VAM_PRECOMPILED_HEADERS "Precompile heavy third-party headers" ON)
option(VAM_UNITY_BUILD "Compile each target's sources in batches (unity build)" ON)
set(VAM_UNITY_BUILD_BATCH_SIZE 8 CACHE STRING "Sources per batch of VAM_UNITY_BUILD")

# A unity build puts the sources of a batch into one translation unit: names in their
# anonymous namespaces must differ, and a file that defines the same one as another
# is left out of the batches (vam_unity_exclude, beside the target's sources).
if(PROJECT_IS_TOP_LEVEL AND VAM_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${VAM_UNITY_BUILD_BATCH_SIZE})
endif()

# vam_unity_exclude(<source>...): compiles the given sources of the current folder on
# their own in a unity build (they define a file-local name another source defines too,
# or they include themselves, as Highway's kernels do).
function(vam_unity_exclude)
  set_source_files_properties(${ARGN} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endfunction()

if(PROJECT_IS_TOP_LEVEL AND VAM_USE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(VAM_CCACHE_PROGRAM ccache)
  if(VAM_CCACHE_PROGRAM)
    # Precompiled headers are cached only with these sloppiness settings (ccache's
    # manual, "Precompiled headers"); paths are hashed relative to the source tree, so
    # two build folders of one clone (the demo's and the tests') share their objects.
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
        "CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime"
        "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}" ${VAM_CCACHE_PROGRAM})
    message(STATUS "Compiling through ${VAM_CCACHE_PROGRAM}")
  endif()
endif()

# vam_precompile_headers(<target> <header>...): precompiles the given system headers
# for <target> when VAM_PRECOMPILED_HEADERS is on (and vam is the top-level project).
function(vam_precompile_headers target)
  if(PROJECT_IS_TOP_LEVEL AND VAM_PRECOMPILED_HEADERS)
    set(headers)
    foreach(h IN LISTS ARGN)
      list(APPEND headers "<${h}>")
    endforeach()
    target_precompile_headers(${target} PRIVATE ${headers})
  endif()
endfunction()
