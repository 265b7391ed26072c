include(VamOmpl)
find_package(Boost REQUIRED COMPONENTS graph)

vam_add_module(planner)
target_link_libraries(vam_planner PUBLIC vam::path vam::trajectory vam_ompl::ompl)
vam_precompile_headers(vam_planner ompl/base/SpaceInformation.h ompl/base/Planner.h ompl/geometric/PathGeometric.h
  boost/graph/adjacency_list.hpp Eigen/Dense)
