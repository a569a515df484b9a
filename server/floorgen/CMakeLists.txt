# server/floorgen: procedural office floors in the upstream bundle format.
add_library(gnbench_floorgen floor.cc floor_files.cc floor_layout.cc floor_raster.cc)
target_include_directories(gnbench_floorgen PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_floorgen PUBLIC gnbench_area PRIVATE nlohmann_json::nlohmann_json)
