# Numbered API examples, each a small program that the tests run (tests/CMakeLists.txt).
file(GLOB vam_api_examples CONFIGURE_DEPENDS [0-9][0-9]_*.cpp)
foreach(src IN LISTS vam_api_examples)
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "plan" AND NOT TARGET vam::planner)
    continue()  # the planning examples need the planner library
  endif()
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE vam::validity)
  if(name MATCHES "plan")
    target_link_libraries(example_${name} PRIVATE vam::planner vam::trajectory)
  endif()
  vam_target_options(example_${name})
endforeach()
