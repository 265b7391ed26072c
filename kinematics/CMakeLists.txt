find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.71 REQUIRED)  # header-only Boost.Geometry for the scene's distances
# Google Highway: SIMD with run-time dispatch for the batch evaluator (batch_kernel.cpp).
find_package(hwy REQUIRED)

vam_add_module(kinematics)
target_link_libraries(vam_kinematics PUBLIC vam::base Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE Boost::headers)
find_package(Threads REQUIRED)
target_link_libraries(vam_kinematics PRIVATE Threads::Threads)
vam_precompile_headers(vam_kinematics Eigen/Dense nlohmann/json.hpp array string vector)
target_link_libraries(vam_kinematics PRIVATE hwy::hwy)
# The kernel re-includes itself once per SIMD target (HWY_TARGET_INCLUDE), and must
# compute the scalar evaluator's bits: no contraction into fused multiply-adds.
target_include_directories(vam_kinematics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_source_files_properties(src/batch_kernel.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>"
  SKIP_PRECOMPILE_HEADERS ON)
vam_unity_exclude(src/batch_kernel.cpp)
