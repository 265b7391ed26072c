# vam::io: the documents the front ends read and write (input files, the one
# transactional output writer). Built on the model; no OMPL.
file(GLOB vam_io_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(vam_io ${vam_io_sources})
add_library(vam::io ALIAS vam_io)
set_target_properties(vam_io PROPERTIES EXPORT_NAME io OUTPUT_NAME vam_io POSITION_INDEPENDENT_CODE ON)
target_include_directories(vam_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vam_io PUBLIC vam::kinematics)
vam_target_options(vam_io)
