# server/leaderboard: benchmark suites (their files, splits and digests), the ranking of a split's
# submissions and the floors of procgen splits (gnbench_leaderboard, which knows no job), and the
# submissions themselves (gnbench_submissions): a split run as a job of server/jobs, its status,
# daily limits, weight sets and standings. It knows no gRPC server: server/service serves it.
add_library(gnbench_leaderboard suite.cc standings.cc procgen.cc)
target_link_libraries(gnbench_leaderboard PUBLIC gnbench_common gnbench_proto PRIVATE gnbench_floorgen yaml-cpp
                      nlohmann_json::nlohmann_json)
target_include_directories(gnbench_leaderboard PUBLIC ${PROJECT_SOURCE_DIR})
add_library(gnbench_submissions submissions.cc submission_episodes.cc submission_status.cc
  submission_weights.cc submission_weight_store.cc)
target_link_libraries(gnbench_submissions PUBLIC gnbench_leaderboard gnbench_jobs
  PRIVATE nlohmann_json::nlohmann_json)
