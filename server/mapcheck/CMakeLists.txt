# server/mapcheck: whether a topological map can be followed (gnbench-maps check) and the builder's
# repair loop (gnbench-maps topo). Above server/expert, whose plan-consistent search it asks; the
# plain builder stays in server/area.
add_library(gnbench_mapcheck map_check.cc map_problem.cc map_repair.cc map_edits.cc)
target_include_directories(gnbench_mapcheck PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_mapcheck PUBLIC gnbench_expert nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads)
