cmake_minimum_required(VERSION 3.21)
project(vam VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Kinetostatic analysis and mode-switching motion planning for the 3-RRR variable actuated mechanism")

option(VAM_BUILD_PLANNER "Build the OMPL-based planner (vam::planner)" ON)
option(VAM_BUILD_EXAMPLES "Build the vam program and the API examples" ${PROJECT_IS_TOP_LEVEL})
option(VAM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(VAM_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(VamTargetOptions)
include(VamFeatures)

# Tests and benchmarks need packages the library does not (Catch2, Google Benchmark):
# AUTO builds them where those are installed (cmake/VamFeatures.cmake).
if(PROJECT_IS_TOP_LEVEL)
  set(vam_optional_default AUTO)
else()
  set(vam_optional_default OFF)
endif()
vam_feature_option(VAM_BUILD_TESTS ${vam_optional_default} "Build the test suite (needs Catch2 2)")
vam_feature_option(VAM_BUILD_BENCHMARKS ${vam_optional_default}
  "Build the benchmarks (vam_microbench needs Google Benchmark)")
vam_feature_wanted(VAM_BUILD_TESTS vam_tests_wanted)
if(vam_tests_wanted)
  find_package(Catch2 2 QUIET)
endif()
vam_feature_resolve(VAM_BUILD_TESTS "${Catch2_FOUND}" "Catch2 2 (Debian: catch2)" VAM_TESTS_ENABLED)
vam_feature_wanted(VAM_BUILD_BENCHMARKS vam_benchmarks_wanted)
if(vam_benchmarks_wanted)
  find_package(benchmark QUIET)
endif()
vam_feature_resolve(VAM_BUILD_BENCHMARKS "${benchmark_FOUND}" "Google Benchmark (Debian: libbenchmark-dev)"
  VAM_MICROBENCH_ENABLED)

add_subdirectory(kinematics)
if(VAM_BUILD_PLANNER)
  add_subdirectory(planner)
endif()
if(VAM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(VAM_TESTS_ENABLED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(vam_benchmarks_wanted)
  add_subdirectory(benchmarks)
endif()
if(VAM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(VamInstall)
