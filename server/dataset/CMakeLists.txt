# server/dataset: behaviour-cloning data (numpy .npz through libzip).
add_library(gnbench_dataset dataset.cc npz_writer.cc)
target_link_libraries(gnbench_dataset PUBLIC gnbench_agents PRIVATE PkgConfig::LIBZIP
  nlohmann_json::nlohmann_json Threads::Threads)
