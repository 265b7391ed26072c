# Benchmark programs: fixed, committed workloads with machine-readable output
# (BENCHMARKS.md says how to run them and what they measured).
# Google Benchmark was looked for by the top level (VAM_BUILD_BENCHMARKS).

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

if(VAM_MICROBENCH_ENABLED)
  add_executable(vam_microbench microbench.cpp reference.cpp)
  target_link_libraries(vam_microbench PRIVATE vam::validity benchmark::benchmark)
  if(TARGET vam::planner)
    target_link_libraries(vam_microbench PRIVATE vam::planner vam::trajectory)
    target_compile_definitions(vam_microbench PRIVATE VAM_HAVE_PLANNER=1 VAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  vam_benchmark_options(vam_microbench)
  # The batch evaluator beside the scalar one, the machine's multiply-add rate, and one
  # RDW evaluation of the design search.
  add_executable(vam_batchbench batch_bench.cpp)
  target_link_libraries(vam_batchbench PRIVATE vam::validity vam::design benchmark::benchmark)
  vam_benchmark_options(vam_batchbench)
  # Inverse dynamics per state, all eight modes, on the table-top example geometry.
  add_executable(vam_dynamicsbench dynamics_bench.cpp)
  target_link_libraries(vam_dynamicsbench PRIVATE vam::validity benchmark::benchmark)
  target_compile_definitions(vam_dynamicsbench PRIVATE VAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vam_benchmark_options(vam_dynamicsbench)
  # The compliance of all eight modes per pose, and 10^6 poses, on the stiff table-top example.
  add_executable(vam_elastostaticsbench elastostatics_bench.cpp)
  target_link_libraries(vam_elastostaticsbench PRIVATE vam::elastostatics vam::validity benchmark::benchmark)
  target_compile_definitions(vam_elastostaticsbench PRIVATE VAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vam_benchmark_options(vam_elastostaticsbench)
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

# A planning benchmark program on the committed queries: vam_query_benchmark(target
# OUTPUT name SOURCES files... LIBS libraries...), linked with CLI11 and nlohmann-json, with
# the query folder and the source tree as VAM_SOURCE_QUERIES_DIR and VAM_SOURCE_DIR.
function(vam_query_benchmark target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "OUTPUT" "SOURCES;LIBS")
  add_executable(${target} ${arg_SOURCES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${arg_OUTPUT})
  target_link_libraries(${target} PRIVATE ${arg_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE VAM_SOURCE_QUERIES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/queries"
                                               VAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vam_benchmark_options(${target})
endfunction()

if(TARGET vam::planner)
  add_executable(vam_trajectory_bench trajectory_bench.cpp)
  set_target_properties(vam_trajectory_bench PROPERTIES OUTPUT_NAME vam-trajectory-bench)
  target_link_libraries(vam_trajectory_bench PRIVATE vam::planner vam::trajectory CLI11::CLI11 nlohmann_json::nlohmann_json)
  vam_benchmark_options(vam_trajectory_bench)

  add_executable(vam_bench vam_bench.cpp bench_run.cpp)
  set_target_properties(vam_bench PROPERTIES OUTPUT_NAME vam-bench)
  target_link_libraries(vam_bench PRIVATE vam::planner CLI11::CLI11 nlohmann_json::nlohmann_json)
  # Its default query set: the source tree's when run from the build, the data folder's
  # when installed (query_files.hpp).
  target_compile_definitions(vam_bench PRIVATE VAM_SOURCE_QUERIES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/queries")
  # Its OMPL logs go into the build folder unless --log-dir says where (never into the
  # folder it was started in, which is often the source tree).
  target_compile_definitions(vam_bench PRIVATE VAM_BENCH_LOG_DIR="${CMAKE_CURRENT_BINARY_DIR}/vam-bench-logs")
  vam_benchmark_options(vam_bench)

  # A prepared roadmap on the same query set: build, file, load and query times.
  vam_query_benchmark(vam_roadmap_bench OUTPUT vam-roadmap-bench SOURCES roadmap_bench.cpp LIBS vam::planner vam::io)
  # Loading a roadmap file: time and peak RSS, on files it generates (roadmap_load.sh).
  add_executable(vam_roadmap_load_bench roadmap_load_bench.cpp)
  set_target_properties(vam_roadmap_load_bench PROPERTIES OUTPUT_NAME vam-roadmap-load-bench)
  target_link_libraries(vam_roadmap_load_bench PRIVATE vam::planner vam::io CLI11::CLI11 nlohmann_json::nlohmann_json)
  vam_benchmark_options(vam_roadmap_load_bench)

  # Torque figures on the committed queries (docs/dynamics.md): torque-limited timing,
  # the kinematic-only timing's torques, the time schedule, single modes against the VAM.
  vam_query_benchmark(vam_dynamics_figures OUTPUT vam-dynamics-figures SOURCES dynamics_figures.cpp
                      LIBS vam::planner vam::trajectory)

  # The duration objective against the length objective's switch-cost sweep.
  vam_query_benchmark(vam_duration_bench OUTPUT vam-duration-bench SOURCES duration_bench.cpp duration_reference.cpp
                      LIBS vam::planner vam::trajectory)

  # The jerk-limited timing of smoothed curves against an independent reference (a direct
  # transcription of the time-optimal problem, solved by NLopt's SLSQP).
  find_package(NLopt REQUIRED)
  if(TARGET NLopt::nlopt_cxx)
    set(vam_bench_nlopt NLopt::nlopt_cxx)
  else()
    set(vam_bench_nlopt NLopt::nlopt)
  endif()
  vam_query_benchmark(vam_jerk_reference OUTPUT vam-jerk-reference SOURCES jerk_reference_bench.cpp jerk_reference.cpp
                      LIBS vam::planner vam::trajectory ${vam_bench_nlopt})

  install(TARGETS vam_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES queries/queries.csv queries/lattice_optima.csv queries/scene_queries.csv
                queries/scene_lattice_optima.csv DESTINATION ${CMAKE_INSTALL_DATADIR}/vam/queries)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vam/scenes)

  # CI: the quick run must not crash nor emit a path that fails the re-check (it never
  # fails on timing), and its logs must load into ompl_benchmark_statistics' database.
  if(VAM_TESTS_ENABLED)
    set(quick_dir ${CMAKE_CURRENT_BINARY_DIR}/quick)
    add_test(NAME vam_bench_quick
      COMMAND vam_bench --quick --queries ${CMAKE_CURRENT_SOURCE_DIR}/queries/queries.csv
              --optima ${CMAKE_CURRENT_SOURCE_DIR}/queries/lattice_optima.csv
              --log-dir ${quick_dir}/logs --json ${quick_dir}/summary.json --markdown ${quick_dir}/summary.md)
    set_tests_properties(vam_bench_quick PROPERTIES TIMEOUT 600 FIXTURES_SETUP vam_bench_logs)
    # Started in another folder with no --queries / --optima, it finds the committed set
    # (query_files.hpp); one short vamrm run per query and a long run beside it.
    set(elsewhere_dir ${CMAKE_CURRENT_BINARY_DIR}/elsewhere)
    file(MAKE_DIRECTORY ${elsewhere_dir})
    add_test(NAME vam_bench_default_queries
      COMMAND vam_bench --planners vamrm --no-single-modes --seeds 1 --time 0.05 --long-time 0.2
              --log-dir logs --json summary.json --markdown summary.md)
    set_tests_properties(vam_bench_default_queries PROPERTIES TIMEOUT 600 WORKING_DIRECTORY ${elsewhere_dir})
    # Keeps the dynamics figures program from rotting: two queries, a small budget.
    add_test(NAME vam_dynamics_figures_smoke
      COMMAND vam_dynamics_figures --count 2 --iterations 100 --repeats 1)
    set_tests_properties(vam_dynamics_figures_smoke PROPERTIES TIMEOUT 300)
    # And the duration benchmark: one query per set and geometry, a small budget, and the
    # time-optimal reference on a small lattice.
    add_test(NAME vam_duration_bench_smoke COMMAND vam_duration_bench --count 1 --iterations 100 --reference-count 1
             --reference-grid 3 --reference-via 1 --json smoke.json)
    set_tests_properties(vam_duration_bench_smoke PROPERTIES TIMEOUT 300 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    # And the jerk reference: one straight curve of the demonstration query, two coarse
    # levels (the program checks nothing here; its figures are in BENCHMARKS.md).
    add_test(NAME vam_jerk_reference_smoke COMMAND vam_jerk_reference --quick --only demo_smoothed/1
             --max-joint-jerk 500 --segments 20 40 --json jerk_reference_smoke.json)
    set_tests_properties(vam_jerk_reference_smoke PROPERTIES TIMEOUT 300 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    find_program(OMPL_BENCHMARK_STATISTICS ompl_benchmark_statistics)
    find_package(Python3 COMPONENTS Interpreter)
    # The figures the docs quote equal what the programs print (scripts/doc-figures.py:
    # `write` regenerates them). It runs vam-dynamics-figures once, about 10 s.
    if(Python3_FOUND)
      add_test(NAME docs_figures
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/doc-figures.py check ${PROJECT_BINARY_DIR})
      set_tests_properties(docs_figures PROPERTIES TIMEOUT 600)
    endif()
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
  # Deflection figures of the stiff table-top example along the demonstration's straight
  # motion (docs/elastostatics.md), and its smoke test.
  add_executable(vam_elastostatics_figures elastostatics_figures.cpp)
  set_target_properties(vam_elastostatics_figures PROPERTIES OUTPUT_NAME vam-elastostatics-figures)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(vam_elastostatics_figures PRIVATE vam::elastostatics vam::validity CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(vam_elastostatics_figures PRIVATE VAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vam_benchmark_options(vam_elastostatics_figures)
  if(VAM_TESTS_ENABLED)
    add_test(NAME vam_elastostatics_figures_smoke COMMAND vam_elastostatics_figures --samples 11)
    set_tests_properties(vam_elastostatics_figures_smoke PROPERTIES TIMEOUT 120)
  endif()

  add_executable(vam_indices_bench indices_bench.cpp)
  find_package(Threads REQUIRED)
  target_link_libraries(vam_indices_bench PRIVATE vam::validity CLI11::CLI11 Threads::Threads)
  vam_benchmark_options(vam_indices_bench)
  # Forward kinematics: all solutions of a reading, one tracking step (docs/forward-kinematics.md).
  add_executable(vam_forward_bench forward_bench.cpp)
  target_link_libraries(vam_forward_bench PRIVATE vam::validity CLI11::CLI11)
  vam_benchmark_options(vam_forward_bench)
  if(VAM_TESTS_ENABLED)
    # Keeps the program from rotting; times nothing.
    add_test(NAME vam_forward_bench_smoke COMMAND vam_forward_bench --readings 2000 --steps 2000 --repeat 1)
    set_tests_properties(vam_forward_bench_smoke PROPERTIES TIMEOUT 120)
  endif()
  if(TARGET vam_python AND VAM_TESTS_ENABLED AND NOT VAM_SANITIZE)
    # Keeps the script and the program from drifting apart; times nothing.
    add_test(NAME python:bench_smoke
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_indices.py
              --cpp $<TARGET_FILE:vam_indices_bench> --side 40 --repeat 1)
    set_tests_properties(python:bench_smoke PROPERTIES TIMEOUT 120
      ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:vam_python>;PYTHONDONTWRITEBYTECODE=1")
    add_test(NAME python:elastostatics_bench_smoke
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_elastostatics.py --side 40 --repeat 1)
    set_tests_properties(python:elastostatics_bench_smoke PROPERTIES TIMEOUT 120
      ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:vam_python>;PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()
