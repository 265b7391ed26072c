# Per-target settings: C++17 through compile features, warnings, optional sanitizers.

# Modules compiled at -O2 whatever the build type's flags, e.g. the sanitizer tree's
# numerical core (scripts/extra-checks.sh): at -O1 Eigen's fixed-size expressions are
# not inlined, and the dynamics, kinematics and timing run 19 % slower there. Under
# VAM_SANITIZE these modules also leave out AddressSanitizer's use-after-scope check
# (every other check stays): it poisons and unpoisons each small Eigen temporary as its
# scope opens and closes, and made the torque-limited timing 2.5 times slower
# (docs/robustness.md).
set(VAM_OPTIMISED_MODULES "" CACHE STRING "Modules (e.g. dynamics;kinematics) compiled at -O2 whatever the build type")
function(vam_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  endif()
  if(VAM_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

# vam_add_module(<module> [<source>...]): the library vam_<module>, alias vam::<module>,
# from <module>/src/**.cpp (the sources of src/ and of its subfolders, which a module may
# sort by role, as planner/src/ does; and any extra sources), with its public headers under
# <module>/include/vam/<module>/, exported as vam::<module>. Call it from the module's
# folder; link it with target_link_libraries(vam_<module> ...).
function(vam_add_module module)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(vam_${module} ${sources} ${ARGN})
  add_library(vam::${module} ALIAS vam_${module})
  set_target_properties(vam_${module} PROPERTIES EXPORT_NAME ${module} OUTPUT_NAME vam_${module}
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(vam_${module} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  vam_target_options(vam_${module})
  if(module IN_LIST VAM_OPTIMISED_MODULES)
    target_compile_options(vam_${module} PRIVATE -O2)
    if(VAM_SANITIZE)
      target_compile_options(vam_${module} PRIVATE -fno-sanitize-address-use-after-scope)
    endif()
  endif()
endfunction()
