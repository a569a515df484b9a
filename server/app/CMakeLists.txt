# server/app: gnbench-server, the gRPC services, the web page and the Slurm pool put together from
# its options (server.h, server_options.h); main.cc parses the flags and makes one Server.
add_library(gnbench_app server.cc server_options.cc)
target_link_libraries(gnbench_app PUBLIC gnbench_service gnbench_web gnbench_workers
  gRPC::grpc++_reflection PRIVATE CLI11::CLI11 Threads::Threads)
add_executable(gnbench-server main.cc)
target_link_libraries(gnbench-server PRIVATE gnbench_app CLI11::CLI11 Threads::Threads)
target_compile_definitions(gnbench-server PRIVATE GNBENCH_DEMO_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps/demo"
  GNBENCH_SUITES_DIR="${PROJECT_SOURCE_DIR}/maps/suites")
add_dependencies(gnbench-server gnbench-worker)
