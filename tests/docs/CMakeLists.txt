# docs/agents.md's worked examples, built and run: the in-process C++ agent (docs/examples) on the
# demo suite. (The remote Python agent, client/python/remote_agent.py, runs in python_client_test
# and in the README tour below.)
add_executable(example_cpp_agent ${PROJECT_SOURCE_DIR}/docs/examples/cpp_agent.cc)
target_link_libraries(example_cpp_agent PRIVATE gnbench_agents)
add_test(NAME docs_cpp_agent_example COMMAND example_cpp_agent ${PROJECT_SOURCE_DIR}/maps/demo/demo.yaml)
# The expert solves the demo suite; the example agent runs it to the end (and is worse).
set_tests_properties(docs_cpp_agent_example PROPERTIES
  ENVIRONMENT "${GNBENCH_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "wall_avoider: [0-9]+ of 24 episodes succeeded.*expert: 24 of 24 episodes succeeded")

# The README's tour (every ```bash block, as written, against a real server on a free port) and
# its results table against results/table1.json; scripts/demo too when this build is build/.
gnbench_script_test(readme_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.py)
set_tests_properties(readme_test PROPERTIES TIMEOUT 1800)
set_tests_properties(readme_test PROPERTIES RESOURCE_LOCK python_stubs)

# docs/python.md's tutorial, its five steps with small counts (a server of its own on a free port).
gnbench_script_test(docs_python_tutorial /usr/bin/python3
  ${PROJECT_SOURCE_DIR}/docs/examples/tutorial.py --out ${PROJECT_BINARY_DIR}/tutorial --small)
set_tests_properties(docs_python_tutorial PROPERTIES
  PASS_REGULAR_EXPRESSION "1\\. dataset: 4 trajectories.*3\\. on 3 demo tasks.*4\\. DAgger: [0-9]+ frames.*5\\. demo-v1 val: job job-")
