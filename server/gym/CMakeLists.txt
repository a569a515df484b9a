# server/gym: the Python environment's core (one area's episodes through the executor's stages,
# observations into caller-owned arrays, built-in agents bound to it); python/ binds it.
add_library(gnbench_gym env_core.cc episode_picture.cc vector_core.cc)
target_link_libraries(gnbench_gym PUBLIC gnbench_agents gnbench_eval)
