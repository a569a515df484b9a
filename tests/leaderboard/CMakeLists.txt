gnbench_test(suite_test SOURCES suite_test.cc LIBS gnbench_leaderboard)
gnbench_test(standings_test SOURCES standings_test.cc LIBS gnbench_leaderboard)
gnbench_test(procgen_test SOURCES procgen_test.cc LIBS gnbench_leaderboard gnbench_floorgen)
