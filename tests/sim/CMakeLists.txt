gnbench_test(sim_test SOURCES sim_test.cc LIBS gnbench_sim Threads::Threads)
gnbench_test(render_test SOURCES render_test.cc LIBS gnbench_sim Threads::Threads)
gnbench_test(render_cli_test SOURCES render_cli_test.cc LIBS gnbench_sim)
add_dependencies(render_cli_test gnbench-render)
gnbench_test(contact_test SOURCES contact_test.cc LIBS gnbench_sim gnbench_eval)
gnbench_test(raycast_identity_test SOURCES raycast_identity_test.cc raycast_reference.cc
             LIBS gnbench_sim)
