include(VamOmpl)
find_package(Boost REQUIRED COMPONENTS graph)
# The roadmap file's checksum (prepared_roadmap_file.cpp compiles xxHash in: no library).
find_path(VAM_XXHASH_INCLUDE_DIR xxhash.h DOC "xxHash's header (Debian: libxxhash-dev)")
if(NOT VAM_XXHASH_INCLUDE_DIR)
  message(FATAL_ERROR "xxhash.h not found: install libxxhash-dev (scripts/install-deps.sh)")
endif()

vam_add_module(planner)
target_link_libraries(vam_planner PUBLIC vam::path vam::trajectory vam_ompl::ompl)
target_include_directories(vam_planner PRIVATE ${VAM_XXHASH_INCLUDE_DIR})
vam_precompile_headers(vam_planner ompl/base/SpaceInformation.h ompl/base/Planner.h ompl/geometric/PathGeometric.h
  boost/graph/adjacency_list.hpp Eigen/Dense)
