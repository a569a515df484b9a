# server/area: map bundles, TopoMap, planner, tasks, drawing; PNG files and the depth colour ramp
# (gnbench_image, shared with the client).
add_library(gnbench_image image_io.cc depth_colour.cc)
target_include_directories(gnbench_image PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_image PRIVATE PNG::PNG)

add_library(gnbench_area area.cc area_proto.cc bundle.cc bundle_graph.cc bundle_mat.cc draw.cc mat_writer.cc planner.cc tasks.cc topo_builder.cc topo_compare.cc
  topo_emit.cc topo_geometry.cc topo_label.cc topo_regions.cc topo_skeleton.cc
  topo_map.cc)
target_include_directories(gnbench_area PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_area PUBLIC Eigen3::Eigen gnbench_common gnbench_proto gnbench_image
  nlohmann_json::nlohmann_json PRIVATE yaml-cpp PNG::PNG PkgConfig::MATIO)
