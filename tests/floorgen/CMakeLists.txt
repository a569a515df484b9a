gnbench_test(floor_test SOURCES floor_test.cc LIBS gnbench_floorgen)
add_dependencies(floor_test gnbench-make-floor gnbench-eval)
