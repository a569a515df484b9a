# The registry, the built-in agents and the data-collection agents.
gnbench_test(agents_test SOURCES registry_test.cc noisy_agent_test.cc relabel_agent_test.cc
  LIBS gnbench_agents nlohmann_json::nlohmann_json)
