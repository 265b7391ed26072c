include(VamOmpl)
find_package(Boost REQUIRED COMPONENTS graph)

file(GLOB vam_planner_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(vam_planner ${vam_planner_sources})
add_library(vam::planner ALIAS vam_planner)
set_target_properties(vam_planner PROPERTIES EXPORT_NAME planner OUTPUT_NAME vam_planner
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(vam_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vam_planner PUBLIC vam::path vam_ompl::ompl)
vam_target_options(vam_planner)
vam_precompile_headers(vam_planner ompl/base/SpaceInformation.h ompl/base/Planner.h ompl/geometric/PathGeometric.h
  boost/graph/adjacency_list.hpp Eigen/Dense)
