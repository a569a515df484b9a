# server/nav: the GraphNav stack's agents (gtl, graphnav, graphnav_pf, phasenet, behavrnn) and the
# model sets they load.
add_library(gnbench_nav behavior_executor.cc gtl_agent.cc subgraph.cc particle_filter.cc
  graphnav_agent.cc baseline_agents.cc localization_plot.cc model_set.cc)
target_link_libraries(gnbench_nav PUBLIC gnbench_eval gnbench_nn)
