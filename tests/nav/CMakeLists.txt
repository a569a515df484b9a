# The GraphNav stack: a test file per unit, one program (the committed networks and the PyTorch
# parity fixtures).
gnbench_test(nav_test SOURCES learned_agents_test.cc behavior_executor_test.cc localization_test.cc
  LIBS gnbench_agents)
set_tests_properties(nav_test PROPERTIES FIXTURES_REQUIRED nn_fixtures)
