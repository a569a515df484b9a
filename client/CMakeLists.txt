# client/: the thin client (gnbench), one file per subcommand in commands/. The Python example lives
# in client/python.
add_executable(gnbench gnbench_client.cc calls.cc connection.cc formatting.cc leaderboard_format.cc
  spec_flags.cc commands/all_commands.cc commands/area.cc commands/areas.cc commands/baselines.cc
  commands/cancel.cc commands/jobs.cc commands/render.cc commands/replay.cc commands/report.cc commands/run.cc
  commands/standings.cc commands/submission.cc commands/submissions.cc commands/submit.cc
  commands/suites.cc commands/watch.cc commands/weights.cc)
target_include_directories(gnbench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench PRIVATE gnbench_common gnbench_proto gnbench_image CLI11::CLI11
  nlohmann_json::nlohmann_json)
