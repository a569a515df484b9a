# server/workers: episodes run outside the server. gnbench-worker (leases episodes over the
# Workers service, runs them, completes them) and the Slurm pool that keeps such workers queued.
add_library(gnbench_workers episode_runner.cc slurm_pool.cc worker_loop.cc)
target_include_directories(gnbench_workers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_workers PUBLIC gnbench_jobs PRIVATE nlohmann_json::nlohmann_json
  Threads::Threads)
add_executable(gnbench-worker worker_main.cc)
target_link_libraries(gnbench-worker PRIVATE gnbench_workers CLI11::CLI11)
target_compile_definitions(gnbench-worker PRIVATE GNBENCH_DEMO_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps/demo")
