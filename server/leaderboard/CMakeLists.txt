# server/leaderboard: benchmark suites (their files, splits and digests) and the ranking of a
# split's submissions, and the floors of procgen splits. It knows no server: server/service runs
# submissions as jobs.
find_package(OpenSSL REQUIRED)
add_library(gnbench_leaderboard suite.cc standings.cc procgen.cc)
target_link_libraries(gnbench_leaderboard PUBLIC gnbench_common gnbench_proto PRIVATE gnbench_floorgen yaml-cpp
                      nlohmann_json::nlohmann_json)
target_include_directories(gnbench_leaderboard PUBLIC ${PROJECT_SOURCE_DIR})
