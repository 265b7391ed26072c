include(VamOmpl)
find_package(Boost REQUIRED COMPONENTS graph)
# The roadmap file's checksum (prepared/prepared_roadmap_file.cpp compiles xxHash in: no library).
find_path(VAM_XXHASH_INCLUDE_DIR xxhash.h DOC "xxHash's header (Debian: libxxhash-dev)")
if(NOT VAM_XXHASH_INCLUDE_DIR)
  message(FATAL_ERROR "xxhash.h not found: install libxxhash-dev (scripts/install-deps.sh)")
endif()

# planner/src is sorted by role (docs/architecture.md): the facade at the top (plan(),
# its request, its bridges; planner_internal.hpp), ompl/ (the state space, validity,
# objectives, the registry of planners and their adapters), vamrm/ (the mode-switching
# roadmap planner and its graph), prepared/ (prepared roadmaps: build, file, query,
# repair), lattice/ and duration/ (the duration objective). The sources find each
# other's internal headers from planner/src.
vam_add_module(planner)
target_link_libraries(vam_planner PUBLIC vam::path vam::trajectory vam_ompl::ompl)
target_include_directories(vam_planner PRIVATE ${VAM_XXHASH_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
vam_precompile_headers(vam_planner ompl/base/SpaceInformation.h ompl/base/Planner.h ompl/geometric/PathGeometric.h
  boost/graph/adjacency_list.hpp Eigen/Dense)
