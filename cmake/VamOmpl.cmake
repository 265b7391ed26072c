# Debian 12's OMPL 1.5.2 exports variables only; wrap them in one imported target.
if(NOT TARGET vam_ompl::ompl)
  find_package(ompl REQUIRED)
  find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
  add_library(vam_ompl::ompl INTERFACE IMPORTED)
  set_target_properties(vam_ompl::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
