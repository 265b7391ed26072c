# vam::elastostatics: the compliance of the platform in each actuating mode
# (docs/elastostatics.md), on the kinematic model.
vam_add_module(elastostatics)
target_link_libraries(vam_elastostatics PUBLIC vam::kinematics)
