# vam::base: what every module uses and that knows nothing of the mechanism: vam::Error,
# the parallel loop, the bounded JSON reader, the input-file reader, number text and the
# overflow-safe deadline. It depends on no other vam module.
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
vam_add_module(base)
target_link_libraries(vam_base PUBLIC nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
