# A project that uses an installed vam through find_package, as a user's would.
cmake_minimum_required(VERSION 3.21)
project(vam_consumer LANGUAGES CXX)

find_package(vam 0.1 REQUIRED)

add_executable(vam_consumer main.cpp)
target_link_libraries(vam_consumer PRIVATE vam::validity)
add_executable(vam_consumer_elastostatics elastostatics_main.cpp)
target_link_libraries(vam_consumer_elastostatics PRIVATE vam::elastostatics)
if(TARGET vam::planner)
  add_executable(vam_consumer_planner planner_main.cpp)
  target_link_libraries(vam_consumer_planner PRIVATE vam::planner)
endif()
