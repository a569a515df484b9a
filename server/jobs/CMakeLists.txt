# server/jobs: the job engine. Job specs, the queue and its scheduler (JobManager), the server's
# own worker threads, leases for outside workers, remote runs' records, events, reports and the
# SQLite store. Its interface holds no gRPC server type (no ServerContext, stream or service): the
# generated messages and grpc::Status only. server/service adapts it to gRPC.
# Episode records to and from their stored form, shared with gnbench-eval's shards.
add_library(gnbench_episode_codec episode_codec.cc)
target_link_libraries(gnbench_episode_codec PUBLIC gnbench_eval gnbench_proto)
add_library(gnbench_jobs area_registry.cc job_leases.cc job_manager.cc job_reads.cc job_remote.cc
  job_episodes.cc job_report.cc job_spec.cc job_store.cc job_store_weights.cc job_storage.cc
  result_check.cc)
target_link_libraries(gnbench_jobs PUBLIC gnbench_agents gnbench_episode_codec gRPC::grpc++
  SQLite::SQLite3 PRIVATE nlohmann_json::nlohmann_json)
