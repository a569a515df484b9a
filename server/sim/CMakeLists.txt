# server/sim: MuJoCo scenes, the robot, stepping, depth rendering.
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/turtlebot_mjcf.cc
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/models/turtlebot.xml
          -DOUT=${PROJECT_BINARY_DIR}/turtlebot_mjcf.cc -DFUNC=TurtlebotMjcf
          -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/models/turtlebot.xml ${PROJECT_SOURCE_DIR}/cmake/embed.cmake)
add_library(gnbench_sim depth_image.cc osmesa_renderer.cc raycast_renderer.cc scene.cc sim.cc
  ${PROJECT_BINARY_DIR}/turtlebot_mjcf.cc)
target_link_libraries(gnbench_sim PUBLIC gnbench_area gnbench_mujoco PRIVATE PkgConfig::OSMESA)
