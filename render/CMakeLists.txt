# vam::render: the pictures (workspace and scene maps, plan.svg, the animation page),
# apart from the numeric core. No OMPL.
vam_add_module(render)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(vam_render PUBLIC vam::path vam::trajectory PRIVATE nlohmann_json::nlohmann_json)
