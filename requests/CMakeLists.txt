# vam::requests: the request layer between the front ends (the vam program, the Python
# module, vam serve) and the libraries (docs/architecture.md, "The request layer"). It
# owns the table of every user-facing option (name, type, unit, bounds, default, help,
# commands), reads option values from any key -> value source (command-line text, Python
# keyword arguments, a JSON body) with messages that name the option as the caller
# spelled it, and turns them into plan jobs: the warnings about options with no effect,
# a roadmap prepared for a scene, the documents that go out. Without the planner
# (-DVAM_BUILD_PLANNER=OFF) it holds the table, the values and the plan along a given
# pose path (along.hpp, along_job.cpp), but not the planning job (plan_job.cpp).
vam_add_module(requests)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(vam_requests PUBLIC vam::path vam::trajectory vam::io nlohmann_json::nlohmann_json PRIVATE vam::design)
if(TARGET vam::planner)
  target_link_libraries(vam_requests PUBLIC vam::planner)
else()
  get_target_property(vam_requests_sources vam_requests SOURCES)
  list(FILTER vam_requests_sources EXCLUDE REGEX "/plan_job\\.cpp$")
  set_target_properties(vam_requests PROPERTIES SOURCES "${vam_requests_sources}")
endif()
vam_precompile_headers(vam_requests nlohmann/json.hpp Eigen/Dense)
