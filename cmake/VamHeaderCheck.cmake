# vam_header_check: compiles every public header (<module>/include/vam/<module>/*.hpp)
# on its own, one translation unit each, so that a header that does not include what it
# uses fails to build. The unity batches and precompiled headers of the other targets
# would supply the missing include and hide it, so this target has neither. The sources
# are generated at configure time (one .cpp per header, under header_check/ in the build
# tree); the target is not part of `all`: build it by name
# (`cmake --build build --target vam_header_check`). A header is checked against its
# module's library (its include paths and dependencies); a header that includes a module
# this tree does not build (the planner's, with -DVAM_BUILD_PLANNER=OFF) is skipped.

set(vam_header_check_modules base kinematics dynamics collision validity elastostatics design path trajectory io render planner requests server)
set(vam_header_check_sources)
set(vam_header_check_links)
foreach(module IN LISTS vam_header_check_modules)
  if(NOT TARGET vam_${module})
    continue()
  endif()
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}/${module}/include"
    "${PROJECT_SOURCE_DIR}/${module}/include/vam/*.hpp")
  foreach(header IN LISTS headers)
    file(STRINGS "${PROJECT_SOURCE_DIR}/${module}/include/${header}" included REGEX "^#include \"vam/[a-z_]+/")
    set(buildable TRUE)
    foreach(line IN LISTS included)
      string(REGEX REPLACE "^#include \"vam/([a-z_]+)/.*" "\\1" used "${line}")
      if(NOT TARGET vam_${used})
        set(buildable FALSE)
      endif()
    endforeach()
    if(NOT buildable)
      continue()
    endif()
    string(REGEX REPLACE "\\.hpp$" ".cpp" source "${PROJECT_BINARY_DIR}/header_check/${header}")
    # Included twice: the second include checks the include guard (#pragma once).
    set(text "#include \"${header}\"\n#include \"${header}\"\n")
    if(EXISTS "${source}")
      file(READ "${source}" old_text)
    else()
      set(old_text "")
    endif()
    if(NOT old_text STREQUAL text)
      file(WRITE "${source}" "${text}")
    endif()
    list(APPEND vam_header_check_sources "${source}")
  endforeach()
  list(APPEND vam_header_check_links vam_${module})
endforeach()

add_library(vam_header_check OBJECT EXCLUDE_FROM_ALL ${vam_header_check_sources})
target_link_libraries(vam_header_check PRIVATE ${vam_header_check_links})
set_target_properties(vam_header_check PROPERTIES UNITY_BUILD OFF DISABLE_PRECOMPILE_HEADERS ON)
vam_target_options(vam_header_check)
