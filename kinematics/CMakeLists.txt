find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

vam_add_module(kinematics)
target_link_libraries(vam_kinematics PUBLIC vam::base Eigen3::Eigen nlohmann_json::nlohmann_json)
vam_precompile_headers(vam_kinematics Eigen/Dense nlohmann/json.hpp array string vector)
