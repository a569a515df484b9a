# docs/agents.md's worked examples, built and run: the in-process C++ agent (docs/examples) on the
# demo suite. (The remote Python agent, client/python/remote_agent.py, runs in python_client_test.)
add_executable(example_cpp_agent ${PROJECT_SOURCE_DIR}/docs/examples/cpp_agent.cc)
target_link_libraries(example_cpp_agent PRIVATE gnbench_agents)
add_test(NAME docs_cpp_agent_example COMMAND example_cpp_agent ${PROJECT_SOURCE_DIR}/maps/demo/demo.yaml)
# The expert solves the demo suite; the example agent runs it to the end (and is worse).
set_tests_properties(docs_cpp_agent_example PROPERTIES
  ENVIRONMENT "${GNBENCH_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "wall_avoider: [0-9]+ of 24 episodes succeeded.*expert: 24 of 24 episodes succeeded")
