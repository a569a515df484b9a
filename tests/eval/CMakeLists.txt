# The judge: a test file per unit, one program; the protocols' replay against the authors' rules
# runs the built-in agents, so it is a program of its own.
gnbench_test(eval_test SOURCES annotator_test.cc annotator_index_test.cc behavior_annotator_test.cc executor_test.cc
  report_test.cc stepped_episode_test.cc stuck_test.cc task_check_test.cc task_test.cc LIBS gnbench_expert nlohmann_json::nlohmann_json)
gnbench_test(protocol_test SOURCES protocol_test.cc LIBS gnbench_agents)
gnbench_test(eval_cli_test SOURCES eval_cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(eval_cli_test gnbench-eval)
