# server/service: the gRPC server (gnbench-server) and its Slurm workers (gnbench-worker).
# Episode records to and from their stored form, shared with gnbench-eval's shards.
add_library(gnbench_episode_codec episode_codec.cc)
target_link_libraries(gnbench_episode_codec PUBLIC gnbench_eval gnbench_proto)
add_library(gnbench_service
  area_registry.cc areas_service.cc auth.cc benchmark_service.cc job_manager.cc
  job_report.cc job_spec.cc job_store.cc leaderboard_service.cc remote_agent.cc submissions.cc
  handlers/cancel_handler.cc handlers/get_area_handler.cc handlers/list_areas_handler.cc
  handlers/list_jobs_handler.cc handlers/remote_run_handler.cc handlers/render_depth_handler.cc
  handlers/report_handler.cc handlers/submit_handler.cc handlers/watch_handler.cc
  slurm_pool.cc worker_service.cc)
target_link_libraries(gnbench_service PUBLIC gnbench_agents gnbench_episode_codec gnbench_leaderboard gRPC::grpc++ SQLite::SQLite3
  PRIVATE nlohmann_json::nlohmann_json)
add_executable(gnbench-server main.cc)
target_link_libraries(gnbench-server PRIVATE gnbench_service gnbench_web gRPC::grpc++_reflection CLI11::CLI11
  Threads::Threads)
target_compile_definitions(gnbench-server PRIVATE GNBENCH_DEMO_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps/demo"
  GNBENCH_SUITES_DIR="${PROJECT_SOURCE_DIR}/maps/suites")
add_executable(gnbench-worker worker_main.cc)
target_link_libraries(gnbench-worker PRIVATE gnbench_service CLI11::CLI11 nlohmann_json::nlohmann_json
  Threads::Threads)
target_compile_definitions(gnbench-worker PRIVATE GNBENCH_DEMO_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps/demo")
add_dependencies(gnbench-server gnbench-worker)
