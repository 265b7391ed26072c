# vam::dynamics: the rigid-body model of docs/dynamics.md resolved from the geometry's
# `dynamics` object (which the geometry file carries, so kinematics reads it), inverse
# dynamics, the static torque criterion and the payload capacity.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
vam_add_module(dynamics)
target_link_libraries(vam_dynamics PUBLIC vam::kinematics Eigen3::Eigen)
vam_precompile_headers(vam_dynamics Eigen/Dense array string vector)
