# vam::path: the OMPL-free path model shared by the planner and the trajectory layer:
# planning settings, mode paths, motion checks and the exact re-check (verify_path),
# and what works on a given pose path without a planner: the mode schedule along it
# (Boost's Dijkstra, header-only), the simplifier and the angle helper.
find_package(Boost 1.71 REQUIRED)
vam_add_module(path)
target_link_libraries(vam_path PUBLIC vam::validity vam::elastostatics PRIVATE Boost::headers)
