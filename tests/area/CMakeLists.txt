gnbench_test(area_test SOURCES area_test.cc LIBS gnbench_area nlohmann_json::nlohmann_json)
gnbench_test(area_bad_input_test SOURCES area_bad_input_test.cc
  LIBS gnbench_area nlohmann_json::nlohmann_json PkgConfig::MATIO)
gnbench_test(planner_test SOURCES planner_test.cc LIBS gnbench_area)
gnbench_test(demo_area_test SOURCES demo_area_test.cc LIBS gnbench_area)
add_dependencies(demo_area_test gnbench-make-demo-area)
gnbench_test(maps_cli_test SOURCES maps_cli_test.cc LIBS gnbench_area nlohmann_json::nlohmann_json)
add_dependencies(maps_cli_test gnbench-maps)
gnbench_test(topo_builder_test SOURCES topo_builder_test.cc LIBS gnbench_area)
# One file per stage of the topological map builder, each on small drawn areas.
gnbench_test(topo_stages_test SOURCES drawn_area.cc topo_label_test.cc topo_skeleton_test.cc
  topo_regions_test.cc topo_geometry_test.cc topo_emit_test.cc LIBS gnbench_area)
