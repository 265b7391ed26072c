# Each test_*.py is one ctest test, run by pytest with the interpreter the module was
# built for and PYTHONPATH set to the build tree (a failing test fails ctest).
if(VAM_SANITIZE)
  # An ASan-instrumented module cannot load into an interpreter started without the
  # runtime; the sanitizer stage covers the library through the C++ tests.
  return()
endif()
file(GLOB vam_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
set(vam_python_env
  "PYTHONPATH=$<TARGET_FILE_DIR:vam_python>"
  "PYTHONDONTWRITEBYTECODE=1"
  "MPLBACKEND=Agg"
  "VAM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "VAM_BINARY_DIR=${PROJECT_BINARY_DIR}"
  "VAM_CMAKE=${CMAKE_COMMAND}"
  "VAM_PYTHON_INSTALL_DIR=${VAM_PYTHON_INSTALL_DIR}")
if(TARGET vam)
  list(APPEND vam_python_env "VAM_CLI=$<TARGET_FILE:vam>")
endif()
foreach(test IN LISTS vam_python_tests)
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python:${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_CURRENT_SOURCE_DIR} ${test})
  set_tests_properties(python:${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "${vam_python_env}")
endforeach()
