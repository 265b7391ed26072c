# vam::server: the JSON API and the built-in page of `vam serve` (docs/serve.md), on
# cpp-httplib. The page's files are compiled in at build time.
set(vam_web_files index.html app.js style.css)
set(vam_web_inputs "")
foreach(name IN LISTS vam_web_files)
  list(APPEND vam_web_inputs "${CMAKE_CURRENT_SOURCE_DIR}/web/${name}")
endforeach()
set(vam_assets_cpp "${CMAKE_CURRENT_BINARY_DIR}/assets.cpp")
add_custom_command(OUTPUT "${vam_assets_cpp}"
  COMMAND ${CMAKE_COMMAND} "-DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web" "-DFILES=${vam_web_files}"
          "-DOUTPUT=${vam_assets_cpp}" -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  DEPENDS ${vam_web_inputs} "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  COMMENT "Embedding the page of vam serve" VERBATIM)

# cpp-httplib: the header, and the compiled library Debian ships beside it (its
# pkg-config file names the definitions it was built with, which the header must see).
find_package(Threads REQUIRED)
add_library(vam_httplib INTERFACE)
target_include_directories(vam_httplib SYSTEM INTERFACE "${VAM_HTTPLIB_INCLUDE_DIR}")
target_link_libraries(vam_httplib INTERFACE Threads::Threads)
if(VAM_HTTPLIB_LIBRARY)
  target_link_libraries(vam_httplib INTERFACE "${VAM_HTTPLIB_LIBRARY}")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(VAM_HTTPLIB_PC QUIET cpp-httplib)
    target_compile_options(vam_httplib INTERFACE ${VAM_HTTPLIB_PC_CFLAGS_OTHER})
  endif()
endif()

file(GLOB vam_server_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(vam_server STATIC ${vam_server_sources} "${vam_assets_cpp}")
add_library(vam::server ALIAS vam_server)
set_target_properties(vam_server PROPERTIES EXPORT_NAME server OUTPUT_NAME vam_server)
target_include_directories(vam_server
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vam_server PUBLIC vam::validity PRIVATE vam::planner vam::trajectory vam::elastostatics vam::io vam::requests vam_httplib)
vam_target_options(vam_server)
