# vam::path: the OMPL-free path model shared by the planner and the trajectory layer:
# planning settings, mode paths, motion checks and the exact re-check (verify_path).
file(GLOB vam_path_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(vam_path ${vam_path_sources})
add_library(vam::path ALIAS vam_path)
set_target_properties(vam_path PROPERTIES EXPORT_NAME path OUTPUT_NAME vam_path POSITION_INDEPENDENT_CODE ON)
target_include_directories(vam_path PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
vam_target_options(vam_path)
target_link_libraries(vam_path PUBLIC vam::kinematics)
