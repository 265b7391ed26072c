# Benchmark programs: fixed, committed workloads with machine-readable output
# (BENCHMARKS.md says how to run them and what they measured).
find_package(benchmark QUIET)

# Timings of unoptimised code mean nothing: the benchmark programs always get the
# Release flags, and say so when the library itself is built otherwise.
separate_arguments(vam_bench_release_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS_RELEASE}")
function(vam_benchmark_options target)
  vam_target_options(${target})
  target_compile_options(${target} PRIVATE "$<$<NOT:$<CONFIG:Release>>:${vam_bench_release_flags}>")
  target_compile_definitions(${target} PRIVATE VAM_BUILD_TYPE="$<CONFIG>")
endfunction()
if(NOT CMAKE_CONFIGURATION_TYPES AND NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(WARNING "Benchmarks in a ${CMAKE_BUILD_TYPE} build measure unoptimised libraries: "
                  "configure with -DCMAKE_BUILD_TYPE=Release")
endif()

if(benchmark_FOUND)
  add_executable(vam_microbench microbench.cpp reference.cpp)
  target_link_libraries(vam_microbench PRIVATE vam::kinematics benchmark::benchmark)
  if(TARGET vam::planner)
    target_link_libraries(vam_microbench PRIVATE vam::planner)
    target_compile_definitions(vam_microbench PRIVATE VAM_HAVE_PLANNER=1 VAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  vam_benchmark_options(vam_microbench)
else()
  message(STATUS "Google Benchmark not found: vam_microbench is not built")
endif()

# The planning benchmark (vam-bench) and the generator of its committed query set.
if(TARGET vam::planner)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(vam_make_queries make_queries.cpp)
  find_package(Threads REQUIRED)
  target_link_libraries(vam_make_queries PRIVATE vam::planner CLI11::CLI11 Threads::Threads)
  vam_benchmark_options(vam_make_queries)
endif()

if(TARGET vam::planner)
  add_executable(vam_bench vam_bench.cpp bench_run.cpp)
  set_target_properties(vam_bench PROPERTIES OUTPUT_NAME vam-bench)
  target_link_libraries(vam_bench PRIVATE vam::planner CLI11::CLI11 nlohmann_json::nlohmann_json)
  vam_benchmark_options(vam_bench)

  # CI: the quick run must not crash nor emit a path that fails the re-check (it never
  # fails on timing), and its logs must load into ompl_benchmark_statistics' database.
  if(VAM_BUILD_TESTS)
    set(quick_dir ${CMAKE_CURRENT_BINARY_DIR}/quick)
    add_test(NAME vam_bench_quick
      COMMAND vam_bench --quick --queries ${CMAKE_CURRENT_SOURCE_DIR}/queries/queries.csv
              --optima ${CMAKE_CURRENT_SOURCE_DIR}/queries/lattice_optima.csv
              --log-dir ${quick_dir}/logs --json ${quick_dir}/summary.json --markdown ${quick_dir}/summary.md)
    set_tests_properties(vam_bench_quick PROPERTIES TIMEOUT 600 FIXTURES_SETUP vam_bench_logs)
    find_program(OMPL_BENCHMARK_STATISTICS ompl_benchmark_statistics)
    find_package(Python3 COMPONENTS Interpreter)
    if(OMPL_BENCHMARK_STATISTICS AND Python3_FOUND)
      add_test(NAME vam_bench_ompl_database
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ompl_database.py
                ${OMPL_BENCHMARK_STATISTICS} ${quick_dir}/logs ${quick_dir}/bench.db)
      set_tests_properties(vam_bench_ompl_database PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED vam_bench_logs)
    endif()
  endif()
endif()

# The Python bindings' overhead: indices of 10^6 poses through vam.Mechanism().indices
# (python_indices.py) against this program doing the same work in C++.
find_package(CLI11 QUIET)
if(CLI11_FOUND)
  add_executable(vam_indices_bench indices_bench.cpp)
  find_package(Threads REQUIRED)
  target_link_libraries(vam_indices_bench PRIVATE vam::kinematics CLI11::CLI11 Threads::Threads)
  vam_benchmark_options(vam_indices_bench)
  if(TARGET vam_python AND (VAM_TESTS_ENABLED OR VAM_BUILD_TESTS) AND NOT VAM_SANITIZE)
    # Keeps the script and the program from drifting apart; times nothing.
    add_test(NAME python:bench_smoke
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_indices.py
              --cpp $<TARGET_FILE:vam_indices_bench> --side 40 --repeat 1)
    set_tests_properties(python:bench_smoke PROPERTIES TIMEOUT 120
      ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:vam_python>;PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()
