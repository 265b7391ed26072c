# vam::path: the OMPL-free path model shared by the planner and the trajectory layer:
# planning settings, mode paths, motion checks and the exact re-check (verify_path).
vam_add_module(path)
target_link_libraries(vam_path PUBLIC vam::kinematics vam::elastostatics)
