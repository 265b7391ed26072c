# vam::design: the geometry whose VAM has the largest regular dextrous workspace
# (docs/conventions.md section 10), searched with NLopt on the batch evaluator.
find_package(NLopt REQUIRED)  # Debian: libnlopt-cxx-dev
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

file(GLOB vam_design_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(vam_design ${vam_design_sources})
add_library(vam::design ALIAS vam_design)
set_target_properties(vam_design PROPERTIES EXPORT_NAME design OUTPUT_NAME vam_design
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(vam_design PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlopt.hpp wraps the C API; Debian ships it with both library variants.
if(TARGET NLopt::nlopt_cxx)
  set(vam_nlopt_target NLopt::nlopt_cxx)
else()
  set(vam_nlopt_target NLopt::nlopt)
endif()
target_link_libraries(vam_design PUBLIC vam::kinematics
  PRIVATE ${vam_nlopt_target} nlohmann_json::nlohmann_json Threads::Threads)
vam_target_options(vam_design)
