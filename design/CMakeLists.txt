# vam::design: the geometry whose VAM has the largest regular dextrous workspace
# (docs/conventions.md section 10), searched with NLopt on the batch evaluator.
find_package(NLopt REQUIRED)  # Debian: libnlopt-cxx-dev
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

vam_add_module(design)
# nlopt.hpp wraps the C API; Debian ships it with both library variants.
if(TARGET NLopt::nlopt_cxx)
  set(vam_nlopt_target NLopt::nlopt_cxx)
else()
  set(vam_nlopt_target NLopt::nlopt)
endif()
target_link_libraries(vam_design PUBLIC vam::validity
  PRIVATE ${vam_nlopt_target} nlohmann_json::nlohmann_json Threads::Threads)
