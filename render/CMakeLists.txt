# vam::render: the pictures (workspace and scene maps, plan.svg, the animation page),
# apart from the numeric core. No OMPL.
file(GLOB vam_render_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(vam_render ${vam_render_sources})
add_library(vam::render ALIAS vam_render)
set_target_properties(vam_render PROPERTIES EXPORT_NAME render OUTPUT_NAME vam_render POSITION_INDEPENDENT_CODE ON)
target_include_directories(vam_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(vam_render PUBLIC vam::path vam::trajectory PRIVATE nlohmann_json::nlohmann_json)
vam_target_options(vam_render)
