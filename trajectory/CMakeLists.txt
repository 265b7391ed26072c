# vam::trajectory: timed motions along mode paths (corner smoothing, curve validation,
# time-optimal timing by composable constraints). Built on vam::path; no OMPL.
vam_add_module(trajectory)
target_link_libraries(vam_trajectory PUBLIC vam::path)
