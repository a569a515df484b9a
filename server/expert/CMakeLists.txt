# server/expert: the privileged expert (lattice search, elastic band, path controllers).
add_library(gnbench_expert lattice_search.cc elastic_band.cc path_controller.cc expert_agent.cc)
target_link_libraries(gnbench_expert PUBLIC gnbench_eval PRIVATE Ceres::ceres)
