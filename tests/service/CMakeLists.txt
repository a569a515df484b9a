gnbench_test(service_test SOURCES service_test.cc LIBS gnbench_sim gnbench_proto gRPC::grpc++)
add_dependencies(service_test gnbench-server gnbench)
gnbench_test(benchmark_test SOURCES benchmark_test.cc
  LIBS gnbench_service gnbench_proto gRPC::grpc++ SQLite::SQLite3)
add_dependencies(benchmark_test gnbench-server gnbench gnbench-eval)
gnbench_test(remote_agent_test SOURCES remote_agent_test.cc LIBS gnbench_eval gnbench_proto gRPC::grpc++)
add_dependencies(remote_agent_test gnbench-server)
gnbench_test(security_test SOURCES security_test.cc LIBS gnbench_proto gRPC::grpc++)
add_dependencies(security_test gnbench-server gnbench)
