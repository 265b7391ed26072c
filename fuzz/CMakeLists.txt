# libFuzzer targets (clang only), one per reader: the CSV reader of the vam program,
# the geometry and scene JSON readers, geometry values straight into the kinematics, the
# planner's path re-check, and (where the planner is built, with OMPL) the prepared
# roadmap file. Each has a seed corpus in corpus/<target>/.
# Run: build/fuzz/fuzz_csv -max_total_time=60 fuzz/corpus/fuzz_csv (docs/robustness.md).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VAM_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
endif()

# Coverage feedback for the libraries the targets exercise (each target's own and those
# below it), not only the targets.
set(vam_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
foreach(lib vam_base vam_kinematics vam_dynamics vam_collision vam_validity vam_elastostatics vam_path
            vam_trajectory vam_io vam_planner)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE ${vam_fuzz_flags})
  endif()
endforeach()

function(vam_add_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${vam_fuzz_flags})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  vam_target_options(${name})
endfunction()

vam_add_fuzzer(fuzz_csv)
target_link_libraries(fuzz_csv PRIVATE vam::io)

vam_add_fuzzer(fuzz_json)
target_link_libraries(fuzz_json PRIVATE vam::kinematics)

vam_add_fuzzer(fuzz_geometry)
target_link_libraries(fuzz_geometry PRIVATE vam::validity)

vam_add_fuzzer(fuzz_scene)
target_link_libraries(fuzz_scene PRIVATE vam::collision)

vam_add_fuzzer(fuzz_verify_path)
target_link_libraries(fuzz_verify_path PRIVATE vam::path)

# The roadmap loader is in the planner, which needs OMPL: built only with the planner.
if(TARGET vam::planner)
  vam_add_fuzzer(fuzz_roadmap)
  target_link_libraries(fuzz_roadmap PRIVATE vam::planner)
endif()
