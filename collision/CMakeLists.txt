# vam::collision: feasibility (docs/conventions.md section 7): the scene, a posture against
# the geometry's joint limits, the collision model and the pose and motion checks. The
# only user of Boost.Geometry (header-only), privately: no public header includes it.
find_package(Boost 1.71 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
vam_add_module(collision)
target_link_libraries(vam_collision PUBLIC vam::kinematics PRIVATE Boost::headers nlohmann_json::nlohmann_json)
vam_precompile_headers(vam_collision Eigen/Dense nlohmann/json.hpp array string vector)
