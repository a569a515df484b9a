# The expert's parts and the expert as a whole: a test file per unit, one program.
gnbench_test(expert_test SOURCES lattice_search_test.cc elastic_band_test.cc path_controller_test.cc
  expert_agent_test.cc LIBS gnbench_expert nlohmann_json::nlohmann_json)
