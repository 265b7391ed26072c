include(VamOmpl)
find_package(Boost REQUIRED COMPONENTS graph)

vam_add_module(planner)
target_link_libraries(vam_planner PUBLIC vam::path vam_ompl::ompl)
# Clock, Found, number(), pose_text() and the byte counts, as prepared_roadmap*.cpp,
# roadmap_graph.cpp and vam/kinematics/number_text.hpp define them.
vam_unity_exclude(src/lattice.cpp src/prepared_roadmap_file.cpp src/planner_endpoints.cpp)
vam_precompile_headers(vam_planner ompl/base/SpaceInformation.h ompl/base/Planner.h ompl/geometric/PathGeometric.h
  boost/graph/adjacency_list.hpp Eigen/Dense)
