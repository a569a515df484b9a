# server/service: the gRPC layer and nothing else. The services (Areas, Benchmark, RemoteAgent,
# Leaderboard, Workers), their handlers, bearer tokens and the remote agent's stream. The job
# engine is server/jobs, the leaderboard server/leaderboard, the programs server/app and
# server/workers.
add_library(gnbench_service
  areas_service.cc auth.cc benchmark_service.cc leaderboard_service.cc remote_agent.cc
  handlers/cancel_handler.cc handlers/film_handler.cc handlers/get_area_handler.cc handlers/list_areas_handler.cc
  handlers/list_jobs_handler.cc handlers/remote_run_handler.cc handlers/render_depth_handler.cc
  handlers/report_handler.cc handlers/submit_handler.cc handlers/watch_handler.cc
  lease_waiters.cc worker_service.cc)
target_link_libraries(gnbench_service PUBLIC gnbench_jobs gnbench_submissions gRPC::grpc++
  PRIVATE gnbench_replay nlohmann_json::nlohmann_json)
# What ListAreas tells a client of the server (the Python package compares the protocol).
target_compile_definitions(gnbench_service PRIVATE GNBENCH_VERSION="${PROJECT_VERSION}"
  GNBENCH_PROTOCOL=${GNBENCH_PROTOCOL})
