# server/workers: episodes run outside the server. gnbench-worker (leases episodes over the
# Workers service, runs them, completes them) and the Slurm pool that keeps such workers queued.
add_library(gnbench_workers slurm_pool.cc)
target_include_directories(gnbench_workers PUBLIC ${PROJECT_SOURCE_DIR})
add_executable(gnbench-worker worker_main.cc)
target_link_libraries(gnbench-worker PRIVATE gnbench_jobs CLI11::CLI11
  nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(gnbench-worker PRIVATE GNBENCH_DEMO_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps/demo")
