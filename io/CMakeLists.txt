# vam::io: the documents the front ends read and write: CSV, plan.json, the workspace
# tables, the trajectory CSV and summary, and the one transactional output writer.
# Used by the vam program, the Python module, the benchmarks and the fuzzers; no OMPL.
file(GLOB vam_io_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(vam_io ${vam_io_sources})
add_library(vam::io ALIAS vam_io)
set_target_properties(vam_io PROPERTIES EXPORT_NAME io OUTPUT_NAME vam_io POSITION_INDEPENDENT_CODE ON)
target_include_directories(vam_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(vam_io PUBLIC vam::path vam::trajectory nlohmann_json::nlohmann_json)
vam_target_options(vam_io)
vam_precompile_headers(vam_io nlohmann/json.hpp Eigen/Dense)
