# client/: the thin client (gnbench). The Python example lives in client/python.
add_executable(gnbench gnbench_client.cc formatting.cc leaderboard_format.cc)
target_include_directories(gnbench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench PRIVATE gnbench_common gnbench_proto gnbench_image CLI11::CLI11
  nlohmann_json::nlohmann_json)
