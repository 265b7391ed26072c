# Added last by the top-level CMakeLists.txt: ctest reads a folder's include files before
# its own tests and after those of the folders added before it, so tests/test_costs.cmake,
# included here, sees every test of the tree (the discovered Catch2 cases, the server,
# browser and benchmark tests) and gives the long ones a COST, which `ctest -j` runs first.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${PROJECT_SOURCE_DIR}/tests/test_costs.cmake")
