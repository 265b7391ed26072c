# The Python module `vam` (docs/conventions.md section 9), built with pybind11 against an interpreter
# that has numpy. VAM_BUILD_PYTHON: AUTO builds it when pybind11, the interpreter's
# headers and numpy are found; ON requires them; OFF skips this folder.
#
# The interpreter: -DPython3_EXECUTABLE=... when given; otherwise the first of the
# system's /usr/bin/python3 and the python3 on PATH that can import numpy (a pyenv or
# venv interpreter on PATH often lacks it). The tests run with the same interpreter.

string(TOUPPER "${VAM_BUILD_PYTHON}" vam_python_mode)
set(vam_python_missing "")
if(NOT Python3_EXECUTABLE)
  find_program(vam_path_python3 NAMES python3 NO_CACHE)
  foreach(candidate /usr/bin/python3 ${vam_path_python3})
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "The Python interpreter the module is built for")
        break()
      endif()
    endif()
  endforeach()
endif()
if(Python3_EXECUTABLE)
  find_package(Python3 3.7 QUIET COMPONENTS Interpreter Development.Module NumPy)
endif()
if(NOT Python3_FOUND)
  set(vam_python_missing "a Python 3 interpreter with numpy and its headers (Debian: python3-dev python3-numpy)")
else()
  find_package(pybind11 2.6 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    set(vam_python_missing "pybind11 (Debian: pybind11-dev)")
  endif()
endif()
find_package(nlohmann_json 3 QUIET)
if(NOT vam_python_missing AND NOT nlohmann_json_FOUND)
  set(vam_python_missing "nlohmann-json (Debian: nlohmann-json3-dev)")
endif()

if(vam_python_missing)
  if(NOT vam_python_mode STREQUAL "AUTO")
    if(Python3_EXECUTABLE)
      set(vam_python_missing "${vam_python_missing} (interpreter: ${Python3_EXECUTABLE})")
    endif()
    message(FATAL_ERROR "VAM_BUILD_PYTHON=${VAM_BUILD_PYTHON} but ${vam_python_missing} was not found. Install it, pass -DPython3_EXECUTABLE=<python with numpy>, "
                        "or configure with -DVAM_BUILD_PYTHON=AUTO to build without the Python module.")
  endif()
  message(STATUS "VAM_BUILD_PYTHON: ${vam_python_missing} not found; the Python module is not built "
                 "(set VAM_BUILD_PYTHON=ON to require it)")
  return()
endif()
message(STATUS "Python module vam: built for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, numpy ${Python3_NumPy_VERSION})")

# The module writes its documents with vam::io, as the `vam` program does (plan.json, the trajectory summary,
# the workspace document, reading an input file), so that both front ends write the
# same fields with the same messages.
set(vam_python_sources src/module.cpp src/convert.cpp src/dynamics.cpp src/elastostatics.cpp src/forward.cpp
    src/indices.cpp src/pose_arrays.cpp src/workspace.cpp)
if(TARGET vam::planner)
  list(APPEND vam_python_sources src/plan.cpp src/roadmap.cpp)
endif()
# NO_EXTRAS: no link-time optimisation (the hot loops live in the libraries, which are
# not built for it, so it only slowed the link); symbols hidden as pybind11 advises.
pybind11_add_module(vam_python MODULE NO_EXTRAS ${vam_python_sources})
set_target_properties(vam_python PROPERTIES OUTPUT_NAME vam LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(vam_python PRIVATE vam::validity vam::elastostatics vam::io nlohmann_json::nlohmann_json)
# vam::render for the colour palette the pictures share (vam.mode_colours).
target_link_libraries(vam_python PRIVATE vam::render)
target_compile_definitions(vam_python PRIVATE VAM_VERSION="${PROJECT_VERSION}")
if(TARGET vam::planner)
  target_link_libraries(vam_python PRIVATE vam::planner vam::trajectory vam::requests)
  target_compile_definitions(vam_python PRIVATE VAM_HAVE_PLANNER=1)
endif()
vam_target_options(vam_python)
vam_precompile_headers(vam_python pybind11/pybind11.h pybind11/numpy.h nlohmann/json.hpp Eigen/Dense)
if(VAM_SANITIZE)
  # An ASan module cannot be loaded by an interpreter that was not started with the
  # runtime preloaded; the sanitizer build tests the library through the C++ tests.
  message(STATUS "Python module vam: built, but its tests are skipped under VAM_SANITIZE")
endif()

# Installed into the interpreter's package directory, relative to the install prefix:
# the interpreter's own when it lies under CMAKE_INSTALL_PREFIX (Debian's
# /usr/local/lib/python3.X/dist-packages for the default prefix), else the standard
# lib/python3.X/site-packages under the prefix.
if(NOT DEFINED VAM_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
      "import os, sys, sysconfig\nprefix = sys.argv[1]\nown = sysconfig.get_path('platlib')\nif os.path.commonpath([own, prefix]) == prefix: print(os.path.relpath(own, prefix))\nelse: print(os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': prefix, 'platbase': prefix}), prefix))"
      "${CMAKE_INSTALL_PREFIX}"
    OUTPUT_VARIABLE vam_python_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR vam_python_dir STREQUAL "")
    set(vam_python_dir "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(VAM_PYTHON_INSTALL_DIR "${vam_python_dir}" CACHE STRING
      "Where `cmake --install` puts the Python module, relative to the install prefix")
endif()
install(TARGETS vam_python LIBRARY DESTINATION "${VAM_PYTHON_INSTALL_DIR}" COMPONENT python)
