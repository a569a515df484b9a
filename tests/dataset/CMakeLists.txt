gnbench_test(dataset_test SOURCES dataset_test.cc LIBS gnbench_dataset nlohmann_json::nlohmann_json)
add_dependencies(dataset_test gnbench-dataset)
