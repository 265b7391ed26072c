# The vam program: one subcommand per file in vam/, each a thin adapter over the
# libraries (docs/architecture.md). Its binary is written to the top of the build tree
# (build/vam) and, for scripts written against earlier versions, linked as
# build/vam.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

file(GLOB vam_cli_sources CONFIGURE_DEPENDS vam/*.cpp)
if(NOT TARGET vam::planner)
  # cmd_roadmap.cpp and planner_list.cpp need the planner library; cmd_plan.cpp without
  # it plans only along a given pose path (--along, vam/requests/along.hpp).
  list(FILTER vam_cli_sources EXCLUDE REGEX "/(cmd_roadmap|planner_list)\\.cpp$")
endif()
if(NOT TARGET vam::server)
  list(FILTER vam_cli_sources EXCLUDE REGEX "/cmd_serve\\.cpp$")
endif()
add_executable(vam ${vam_cli_sources})
set_target_properties(vam PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
target_link_libraries(vam PRIVATE vam::validity vam::elastostatics vam::io vam::requests vam::render vam::design
  vam::trajectory CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET vam::planner)
  target_link_libraries(vam PRIVATE vam::planner)
  target_compile_definitions(vam PRIVATE VAM_HAVE_PLANNER=1)
endif()
if(TARGET vam::server)
  target_link_libraries(vam PRIVATE vam::server)
  target_compile_definitions(vam PRIVATE VAM_HAVE_SERVER=1)
endif()
target_compile_definitions(vam PRIVATE VAM_VERSION="${PROJECT_VERSION}")
vam_target_options(vam)
vam_precompile_headers(vam CLI/CLI.hpp nlohmann/json.hpp Eigen/Dense)
add_custom_command(TARGET vam POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory "${PROJECT_BINARY_DIR}/examples"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "../vam" "${PROJECT_BINARY_DIR}/apps/vam"
  VERBATIM)
install(TARGETS vam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
