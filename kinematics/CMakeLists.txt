find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.71 REQUIRED)  # header-only Boost.Geometry for the scene's distances

vam_add_module(kinematics)
target_link_libraries(vam_kinematics PUBLIC vam::base Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE Boost::headers)
vam_precompile_headers(vam_kinematics Eigen/Dense nlohmann/json.hpp array string vector)
