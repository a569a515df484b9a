# maps/: the generator of the project's own demo area.
add_executable(gnbench-make-demo-area make_demo_area.cc)
target_link_libraries(gnbench-make-demo-area PRIVATE gnbench_area CLI11::CLI11
  nlohmann_json::nlohmann_json PkgConfig::MATIO yaml-cpp)
