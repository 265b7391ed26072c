# vam::requests: the request layer between the front ends (the vam program, the Python
# module, vam serve) and the libraries (docs/architecture.md, "The request layer"). It
# owns the table of every user-facing option (name, type, unit, bounds, default, help,
# commands), reads option values from any key -> value source (command-line text, Python
# keyword arguments, a JSON body) into the libraries' requests with messages that name
# the option as the caller spelled it, gives the warnings about options with no effect,
# prepares a roadmap for a scene, and assembles the documents that go out.
vam_add_module(requests)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(vam_requests PUBLIC vam::planner vam::trajectory vam::io nlohmann_json::nlohmann_json)
vam_precompile_headers(vam_requests nlohmann/json.hpp Eigen/Dense)
