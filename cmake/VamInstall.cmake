include(CMakePackageConfigHelpers)

set(VAM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/vam")
set(vam_export_targets vam_base vam_kinematics vam_dynamics vam_collision vam_validity vam_elastostatics vam_design vam_path vam_trajectory vam_io vam_render
  vam_requests)
if(TARGET vam_planner)
  list(APPEND vam_export_targets vam_planner)
endif()

install(TARGETS ${vam_export_targets} EXPORT vamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY base/include/vam kinematics/include/vam dynamics/include/vam collision/include/vam validity/include/vam elastostatics/include/vam io/include/vam design/include/vam path/include/vam
  trajectory/include/vam render/include/vam requests/include/vam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET vam_planner)
  install(DIRECTORY planner/include/vam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES cmake/VamOmpl.cmake DESTINATION ${VAM_INSTALL_CMAKEDIR})
endif()
install(EXPORT vamTargets NAMESPACE vam:: DESTINATION ${VAM_INSTALL_CMAKEDIR})

set(VAM_WITH_PLANNER OFF)
if(TARGET vam_planner)
  set(VAM_WITH_PLANNER ON)
endif()
configure_package_config_file(cmake/vamConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/vamConfig.cmake"
  INSTALL_DESTINATION ${VAM_INSTALL_CMAKEDIR})
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/vamConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/vamConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/vamConfigVersion.cmake"
  DESTINATION ${VAM_INSTALL_CMAKEDIR})

# The build tree is a package too: find_package(vam) with -Dvam_DIR=<build dir> (or the
# build dir on CMAKE_PREFIX_PATH) finds this folder's vamConfig.cmake, which includes
# the targets exported here and VamOmpl.cmake copied beside it; headers come from the
# source tree, libraries from the build tree.
export(EXPORT vamTargets NAMESPACE vam:: FILE "${CMAKE_CURRENT_BINARY_DIR}/vamTargets.cmake")
if(TARGET vam_planner)
  configure_file(cmake/VamOmpl.cmake "${CMAKE_CURRENT_BINARY_DIR}/VamOmpl.cmake" COPYONLY)
endif()
