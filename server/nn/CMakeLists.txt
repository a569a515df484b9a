# server/nn: Eigen inference and weight files.
add_library(gnbench_nn weights.cc layers.cc behavior_net.cc parity.cc graph_net.cc
  graph_localizer.cc sequence_net.cc ensemble.cc)
target_include_directories(gnbench_nn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_nn PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)
