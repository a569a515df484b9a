# server/eval: the judge (tasks, annotators, the episode executor, metrics, reports). It links no
# agent: agents are handed to it through server/eval/agent.h.
add_library(gnbench_eval annotator.cc behavior_annotator.cc episode.cc executor.cc plots.cc report.cc
  stepped_episode.cc stuck.cc task_check.cc
  task.cc)
target_link_libraries(gnbench_eval PUBLIC gnbench_sim PRIVATE nlohmann_json::nlohmann_json
  Threads::Threads)
