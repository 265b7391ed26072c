# vam::validity: the validity rule that combines the indices, feasibility and the per-mode
# criteria (ModeEvaluator, mode_evaluator.hpp), and what is built on it: the SIMD batch
# evaluator (batch.hpp), the workspace maps and RDW (workspace.hpp) and the payload map
# (payload_map.hpp).
find_package(hwy REQUIRED)  # Google Highway: SIMD with run-time dispatch (batch_kernel.cpp)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
vam_add_module(validity)
target_link_libraries(vam_validity PUBLIC vam::dynamics vam::collision Eigen3::Eigen PRIVATE hwy::hwy)
vam_precompile_headers(vam_validity Eigen/Dense array string vector)
# The kernel re-includes itself once per SIMD target (HWY_TARGET_INCLUDE), and must
# compute the scalar evaluator's bits: no contraction into fused multiply-adds.
target_include_directories(vam_validity PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_source_files_properties(src/batch_kernel.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>"
  SKIP_PRECOMPILE_HEADERS ON)
vam_unity_exclude(src/batch_kernel.cpp)
