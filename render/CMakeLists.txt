# vam::render: the pictures (workspace and scene maps, plan.svg, the animation page),
# apart from the numeric core. No OMPL.
vam_add_module(render)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(vam_render PUBLIC vam::path vam::trajectory PRIVATE nlohmann_json::nlohmann_json)
# Each picture has its own num() (workspace_svg.cpp keeps its in the batch).
vam_unity_exclude(src/plan_svg.cpp src/scene_svg.cpp src/torque_plot.cpp)
