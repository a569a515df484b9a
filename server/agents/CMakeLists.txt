# server/agents: the agent registry, the built-in agents, and the data-collection agents.
add_library(gnbench_agents registry.cc builtin.cc noisy_agent.cc relabel_agent.cc)
target_link_libraries(gnbench_agents PUBLIC gnbench_expert gnbench_nav)
target_compile_definitions(gnbench_agents PRIVATE
  GNBENCH_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/compact")
