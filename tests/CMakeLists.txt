# Catch2 was found by the top level (VAM_BUILD_TESTS).
include(Catch)

# Catch2's main is compiled once for every test executable (the single header's
# implementation is the slowest translation unit of the suite).
add_library(vam_catch_main STATIC catch_main.cpp)
target_link_libraries(vam_catch_main PUBLIC Catch2::Catch2)
vam_target_options(vam_catch_main)
# The tests' own code (Catch2's runner, the assertions, the helpers) is compiled at -O1:
# their time is spent in the libraries, which keep the build type's flags. -O1 compiles
# the suite in about 0.75 of the CPU time of -O3 (docs/building.md); a Debug build keeps
# -O0. The precompiled header below gets the same option, as GCC compiles a source that
# uses a precompiled header at the optimisation level the header was built with.
set(vam_test_optimisation)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(vam_test_optimisation "$<$<NOT:$<CONFIG:Debug>>:-O1>")
endif()
target_compile_options(vam_catch_main PRIVATE ${vam_test_optimisation})

# The definitions every test executable gets (where the program, the sources and the
# build tree are).
set(vam_test_definitions VAM_CLI="$<TARGET_FILE:vam>" VAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VAM_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One precompiled header (Catch2, Eigen) for all the test executables, built once by a
# target of its own with their flags and reused by each (it was built once per
# executable: seven times).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(vam_test_pch OBJECT pch_anchor.cpp)
target_link_libraries(vam_test_pch PRIVATE Catch2::Catch2 Eigen3::Eigen)
target_compile_definitions(vam_test_pch PRIVATE ${vam_test_definitions})
vam_target_options(vam_test_pch)
target_compile_options(vam_test_pch PRIVATE ${vam_test_optimisation})
vam_precompile_headers(vam_test_pch catch2/catch.hpp Eigen/Dense)

# One test executable per module folder; every *.cpp in it is a test source. Each source
# puts its contents in a namespace named after the file (docs/building.md), so that the
# sources of a folder compile in unity batches without their helpers clashing.
function(vam_add_test_module name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE vam_catch_main ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${vam_test_definitions})
  vam_target_options(${name})
  target_compile_options(${name} PRIVATE ${vam_test_optimisation})
  if(PROJECT_IS_TOP_LEVEL AND VAM_PRECOMPILED_HEADERS)
    target_precompile_headers(${name} REUSE_FROM vam_test_pch)
  endif()
  # --warn NoTests: a ctest entry whose name matches no test case fails instead of passing
  # with nothing run (CMake's lists split a test name with a ';', and merge one with an
  # unbalanced '[' or ']' into the next, into such entries).
  # Without the planner, the test cases tagged [planner] (they run `vam plan`, `vam roadmap`
  # or `vam serve`) are not registered: they are left out, not failed. The same for the
  # [sweep] cases in the sanitizer tree.
  set(planner_spec)
  if(NOT TARGET vam::planner)
    set(planner_spec "~[planner]")
  endif()
  # Under the sanitizers the sweeps, tagged [sweep], are left out: each repeats over many
  # queries or schedules code that smaller cases drive there too (docs/robustness.md).
  if(VAM_SANITIZE)
    string(APPEND planner_spec "~[sweep]")
  endif()
  # The cases that share an expensive fixture built once per process (a function-local
  # static, such as a prepared roadmap) are tagged [shared_fixture] and run as one ctest
  # entry per executable, which builds the fixture once instead of once per case.
  set(shared FALSE)
  foreach(source IN LISTS sources)
    file(STRINGS ${source} hits REGEX "\\[shared_fixture\\]")
    if(hits)
      set(shared TRUE)
    endif()
  endforeach()
  set(spec "${planner_spec}")
  if(shared)
    set(spec "${planner_spec}~[shared_fixture]")
    add_test(NAME "${name}:the cases that share one fixture" COMMAND ${name} "${planner_spec}[shared_fixture]" --warn NoTests)
    set_tests_properties("${name}:the cases that share one fixture" PROPERTIES TIMEOUT 900)
  endif()
  if(spec)
    set(spec TEST_SPEC "${spec}")
  endif()
  catch_discover_tests(${name} ${spec} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600)
endfunction()

find_package(nlohmann_json 3 REQUIRED)
# Each module's tests link that module alone (and what it builds on), so a test that
# reaches past its module's dependencies does not link.
vam_add_test_module(test_base base vam::base)
vam_add_test_module(test_kinematics kinematics vam::validity)
vam_add_test_module(test_dynamics dynamics vam::dynamics)
vam_add_test_module(test_collision collision vam::collision nlohmann_json::nlohmann_json)
vam_add_test_module(test_validity validity vam::validity vam::render nlohmann_json::nlohmann_json)
vam_add_test_module(test_design design vam::design nlohmann_json::nlohmann_json)
vam_add_test_module(test_elastostatics elastostatics vam::elastostatics vam::collision)
vam_add_test_module(test_io io vam::io)
vam_add_test_module(test_path path vam::path)
vam_add_test_module(test_trajectory trajectory vam::trajectory vam::io)
vam_add_test_module(test_render render vam::render)
if(TARGET vam::planner)
  vam_add_test_module(test_planner planner vam::planner vam::trajectory vam::io nlohmann_json::nlohmann_json)
endif()
vam_add_test_module(test_cli cli vam::validity vam::elastostatics nlohmann_json::nlohmann_json)
if(TARGET test_cli)
  add_dependencies(test_cli vam)
endif()

# The Python module's tests (pytest), when the module is built.
if(TARGET vam_python)
  add_subdirectory(python)
endif()

# find_package(vam) from an install tree, by a separate consumer project ...
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test -P ${PROJECT_SOURCE_DIR}/cmake/ConsumerTest.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 900)
# ... and from the build tree itself (its exported package config), with no install.
add_test(NAME consumer_build_tree
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-build-tree-test -DFROM=build-tree
          -P ${PROJECT_SOURCE_DIR}/cmake/ConsumerTest.cmake)
set_tests_properties(consumer_build_tree PROPERTIES TIMEOUT 900)

# The numbered API examples run as tests.
file(GLOB vam_api_example_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/[0-9][0-9]_*.cpp)
foreach(src IN LISTS vam_api_example_sources)
  get_filename_component(name ${src} NAME_WE)
  if(TARGET example_${name})
    add_test(NAME example:${name} COMMAND example_${name})
    set_tests_properties(example:${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  endif()
endforeach()

# `vam serve`: the HTTP test (Python's standard library only) and the page in a
# headless Chromium (puppeteer-core, installed into the build tree by a setup test;
# skipped, and reported as skipped, where Chromium or puppeteer-core cannot be had).
if(TARGET vam_server)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME server_http COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/server/test_server.py
             $<TARGET_FILE:vam>)
    set_tests_properties(server_http PROPERTIES TIMEOUT 300)
    # Hostile and heavy use: chunked bodies, Host, Content-Type, 405, trickling clients,
    # the plan cap, SIGTERM mid-plan, memory after 30 plans and under large requests.
    add_test(NAME server_limits COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/server/test_server_limits.py
             $<TARGET_FILE:vam>)
    set_tests_properties(server_limits PROPERTIES TIMEOUT 300)
    # POST /api/forward against `vam forward` on the same readings, and its bad bodies.
    add_test(NAME server_forward COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/server/test_server_forward.py
             $<TARGET_FILE:vam>)
    set_tests_properties(server_forward PROPERTIES TIMEOUT 300)
    # POST /api/indices with a process wrench against `vam indices --process-wrench`.
    add_test(NAME server_deflection COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/server/test_server_deflection.py
             $<TARGET_FILE:vam>)
    set_tests_properties(server_deflection PROPERTIES TIMEOUT 300)
    # /api/map's payload layer against vam workspace's payload_phi.csv.
    add_test(NAME server_payload COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/server/test_server_payload.py
             $<TARGET_FILE:vam>)
    set_tests_properties(server_payload PROPERTIES TIMEOUT 300)
    # The load benchmark (BENCHMARKS.md) at a small count: no failed request, a clean exit.
    add_test(NAME server_load_smoke COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/benchmarks/serve_load.py
             --vam $<TARGET_FILE:vam> --requests 200 --clients 8 --plan-iterations 200 --check)
    set_tests_properties(server_load_smoke PROPERTIES TIMEOUT 300)
    # The soak benchmark (BENCHMARKS.md) for 15 s: only the statuses each kind may get.
    add_test(NAME server_soak_smoke COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/benchmarks/serve_soak.py
             --vam $<TARGET_FILE:vam> --minutes 0.25 --check)
    set_tests_properties(server_soak_smoke PROPERTIES TIMEOUT 300)
  endif()
  find_program(VAM_NODE node)
  find_program(VAM_NPM npm)
  find_program(VAM_CHROMIUM NAMES chromium chromium-browser)
  set(vam_node_dir "${PROJECT_BINARY_DIR}/browser-test")
  add_test(NAME server_browser_setup
           COMMAND ${CMAKE_COMMAND} -DNPM=${VAM_NPM} -DPREFIX=${vam_node_dir}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/server/install_puppeteer.cmake)
  set_tests_properties(server_browser_setup PROPERTIES FIXTURES_SETUP vam_browser TIMEOUT 300)
  if(VAM_NODE)
    add_test(NAME server_browser
             COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${vam_node_dir}/node_modules CHROMIUM=${VAM_CHROMIUM}
                     SCREENSHOT_DIR=${PROJECT_BINARY_DIR}/screenshots
                     ${VAM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/server/browser_test.mjs $<TARGET_FILE:vam>)
  else()
    add_test(NAME server_browser
             COMMAND sh -c "echo 'SKIPPED: node not found'; if [ -n \"$VAM_REQUIRE_BROWSER\" ]; then exit 1; fi; exit 77")
  endif()
  set_tests_properties(server_browser PROPERTIES FIXTURES_REQUIRED vam_browser SKIP_RETURN_CODE 77 TIMEOUT 300)
  # The --animate page: its mode key, speed control, marker of P and steady view.
  if(VAM_NODE)
    add_test(NAME render_animate_browser
             COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${vam_node_dir}/node_modules CHROMIUM=${VAM_CHROMIUM}
                     SCREENSHOT_DIR=${PROJECT_BINARY_DIR}/screenshots
                     ${VAM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/render/animate_browser_test.mjs $<TARGET_FILE:vam>)
    set_tests_properties(render_animate_browser PROPERTIES FIXTURES_REQUIRED vam_browser SKIP_RETURN_CODE 77 TIMEOUT 300)
    # The page's payload layer (a geometry with a torque limit and gravity).
    add_test(NAME server_payload_browser
             COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${vam_node_dir}/node_modules CHROMIUM=${VAM_CHROMIUM}
                     SCREENSHOT_DIR=${PROJECT_BINARY_DIR}/screenshots
                     ${VAM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/server/payload_layer_browser_test.mjs $<TARGET_FILE:vam>)
    set_tests_properties(server_payload_browser PROPERTIES FIXTURES_REQUIRED vam_browser SKIP_RETURN_CODE 77 TIMEOUT 300)
    # The page's deflection column and assembly-mode panel (a geometry with elastostatics).
    add_test(NAME server_panels_browser
             COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${vam_node_dir}/node_modules CHROMIUM=${VAM_CHROMIUM}
                     SCREENSHOT_DIR=${PROJECT_BINARY_DIR}/screenshots
                     ${VAM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/server/page_panels_browser_test.mjs $<TARGET_FILE:vam>)
    set_tests_properties(server_panels_browser PROPERTIES FIXTURES_REQUIRED vam_browser SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
endif()
