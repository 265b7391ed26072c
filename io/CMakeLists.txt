# vam::io: the documents the front ends read and write: CSV, plan.json, the workspace
# tables, the trajectory CSV and summary, the one transactional output writer, and the
# warnings about options that the program and the Python module both give.
# Used by the vam program, the Python module, the benchmarks and the fuzzers; no OMPL.
vam_add_module(io)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(vam_io PUBLIC vam::path vam::trajectory nlohmann_json::nlohmann_json)
vam_precompile_headers(vam_io nlohmann/json.hpp Eigen/Dense)
