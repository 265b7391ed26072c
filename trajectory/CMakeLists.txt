# vam::trajectory: timed motions along mode paths (corner smoothing, curve validation,
# time-optimal timing by composable constraints). Built on vam::path; no OMPL.
vam_add_module(trajectory)
target_link_libraries(vam_trajectory PUBLIC vam::path)
# The optimised jerk-limited candidate (jerk_optimal.hpp) is solved by NLopt's SLSQP, a
# private dependency (Debian: libnlopt-dev).
find_package(NLopt REQUIRED)
target_link_libraries(vam_trajectory PRIVATE NLopt::nlopt)
