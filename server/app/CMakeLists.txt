# server/app: gnbench-server, the gRPC services, the web page and the Slurm pool put together.
add_executable(gnbench-server main.cc)
target_link_libraries(gnbench-server PRIVATE gnbench_service gnbench_web gnbench_workers
  gRPC::grpc++_reflection CLI11::CLI11 Threads::Threads)
target_compile_definitions(gnbench-server PRIVATE GNBENCH_DEMO_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps/demo"
  GNBENCH_SUITES_DIR="${PROJECT_SOURCE_DIR}/maps/suites")
add_dependencies(gnbench-server gnbench-worker)
