# vam::trajectory: timed motions along mode paths (corner smoothing, curve validation,
# time-optimal timing by composable constraints). Built on vam::path; no OMPL.
file(GLOB vam_trajectory_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(vam_trajectory ${vam_trajectory_sources})
add_library(vam::trajectory ALIAS vam_trajectory)
set_target_properties(vam_trajectory PROPERTIES EXPORT_NAME trajectory OUTPUT_NAME vam_trajectory POSITION_INDEPENDENT_CODE ON)
target_include_directories(vam_trajectory PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
vam_target_options(vam_trajectory)
target_link_libraries(vam_trajectory PUBLIC vam::path)
