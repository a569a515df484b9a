cmake_minimum_required(VERSION 3.22)
project(gnbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# GCC 12 reports false -Wrestrict positives inside std::string (GCC bug 105329).
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
# Debian's mujoco CMake package names a qhull include folder that no package installs; use the
# library and header directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(gnbench_mujoco INTERFACE)
target_link_libraries(gnbench_mujoco INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(gnbench_mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)

include(CTest)
enable_testing()

# ---- proto/: the schema shared by server and clients
add_library(gnbench_proto proto/gnbench.proto)
protobuf_generate(TARGET gnbench_proto LANGUAGE cpp IMPORT_DIRS ${CMAKE_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_BINARY_DIR})
protobuf_generate(TARGET gnbench_proto LANGUAGE grpc GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_BINARY_DIR})
target_include_directories(gnbench_proto PUBLIC ${CMAKE_BINARY_DIR})
target_link_libraries(gnbench_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# ---- PNG files (shared by the server and the thin client)
add_library(gnbench_image server/area/image_io.cc)
target_include_directories(gnbench_image PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gnbench_image PRIVATE PNG::PNG)

# ---- server/area: map bundles, TopoMap, planner, tasks, drawing
add_library(gnbench_area
  server/area/area.cc
  server/area/area_proto.cc
  server/area/bundle.cc
  server/area/draw.cc
  server/area/planner.cc
  server/area/tasks.cc
  server/area/topo_map.cc)
target_include_directories(gnbench_area PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gnbench_area PUBLIC Eigen3::Eigen gnbench_proto gnbench_image
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json PNG::PNG PkgConfig::MATIO)

add_executable(gnbench-maps server/cli/gnbench_maps.cc)
target_link_libraries(gnbench-maps PRIVATE gnbench_area CLI11::CLI11)

# ---- server/sim: MuJoCo scenes, the robot, stepping, depth rendering
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/turtlebot_mjcf.cc
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/models/turtlebot.xml
          -DOUT=${CMAKE_BINARY_DIR}/turtlebot_mjcf.cc -DFUNC=TurtlebotMjcf -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/models/turtlebot.xml ${CMAKE_SOURCE_DIR}/cmake/embed.cmake)
add_library(gnbench_sim
  server/sim/depth_image.cc
  server/sim/osmesa_renderer.cc
  server/sim/raycast_renderer.cc
  server/sim/scene.cc
  server/sim/sim.cc
  ${CMAKE_BINARY_DIR}/turtlebot_mjcf.cc)
target_link_libraries(gnbench_sim PUBLIC gnbench_area gnbench_mujoco PRIVATE PkgConfig::OSMESA)

add_executable(gnbench-render server/cli/gnbench_render.cc)
target_link_libraries(gnbench-render PRIVATE gnbench_sim CLI11::CLI11)

add_executable(bench_render server/cli/bench_render.cc)
target_link_libraries(bench_render PRIVATE gnbench_sim CLI11::CLI11 nlohmann_json::nlohmann_json)

# ---- server/eval: tasks, annotation, agents, episodes, metrics, reports
find_package(Ceres REQUIRED)
add_library(gnbench_eval
  server/eval/annotator.cc
  server/eval/behavior_annotator.cc
  server/eval/noise.cc
  server/eval/relabel.cc
  server/eval/plots.cc
  server/eval/episode.cc
  server/eval/expert.cc
  server/eval/report.cc
  server/eval/suite.cc
  server/eval/task.cc)
target_link_libraries(gnbench_eval PUBLIC gnbench_sim PRIVATE Ceres::ceres nlohmann_json::nlohmann_json Threads::Threads)

add_executable(gnbench-eval server/cli/gnbench_eval.cc)
target_link_libraries(gnbench-eval PRIVATE gnbench_eval gnbench_nav CLI11::CLI11)
target_compile_definitions(gnbench-eval PRIVATE GNBENCH_DEMO_MAPS_DIR="${CMAKE_SOURCE_DIR}/maps/demo")

add_executable(bench_episode server/cli/bench_episode.cc)
target_link_libraries(bench_episode PRIVATE gnbench_eval gnbench_nav CLI11::CLI11 nlohmann_json::nlohmann_json)

# ---- server/nn: Eigen inference and weight files
find_package(ZLIB REQUIRED)
add_library(gnbench_nn server/nn/weights.cc server/nn/layers.cc server/nn/behavior_net.cc server/nn/parity.cc
  server/nn/graph_net.cc server/nn/graph_localizer.cc server/nn/sequence_net.cc server/nn/ensemble.cc)
target_include_directories(gnbench_nn PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gnbench_nn PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)

add_executable(bench_nn server/cli/bench_nn.cc)
target_link_libraries(bench_nn PRIVATE gnbench_nn CLI11::CLI11)

# ---- server/nav: the GraphNav stack's agents (gtl, graphnav, graphnav_pf, phasenet, behavrnn)
add_library(gnbench_nav server/nav/behavior_executor.cc server/nav/gtl_agent.cc server/nav/subgraph.cc
  server/nav/particle_filter.cc server/nav/graphnav_agent.cc server/nav/baseline_agents.cc server/nav/agents.cc
  server/nav/localization_plot.cc)
target_link_libraries(gnbench_nav PUBLIC gnbench_eval gnbench_nn)
target_compile_definitions(gnbench_nav PRIVATE GNBENCH_MODELS_DIR="${CMAKE_SOURCE_DIR}/models/compact")
add_executable(gnbench-fig6 server/cli/gnbench_fig6.cc)
target_link_libraries(gnbench-fig6 PRIVATE gnbench_nav CLI11::CLI11)

# ---- server/dataset: behaviour-cloning data (numpy .npz through libzip)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
add_library(gnbench_dataset server/dataset/dataset.cc server/dataset/npz_writer.cc)
target_link_libraries(gnbench_dataset PUBLIC gnbench_eval PRIVATE PkgConfig::LIBZIP nlohmann_json::nlohmann_json Threads::Threads)
add_executable(gnbench-dataset server/cli/gnbench_dataset.cc)
target_link_libraries(gnbench-dataset PRIVATE gnbench_dataset gnbench_nav CLI11::CLI11)
target_compile_definitions(gnbench-dataset PRIVATE GNBENCH_DEMO_MAPS_DIR="${CMAKE_SOURCE_DIR}/maps/demo")

# ---- server/service: the gRPC server; client/: the thin client
add_library(gnbench_service
  server/service/area_registry.cc
  server/service/areas_service.cc
  server/service/handlers/get_area_handler.cc
  server/service/handlers/list_areas_handler.cc
  server/service/handlers/render_depth_handler.cc
  server/service/auth.cc
  server/service/benchmark_service.cc
  server/service/episode_codec.cc
  server/service/job_manager.cc
  server/service/job_report.cc
  server/service/job_spec.cc
  server/service/job_store.cc
  server/service/handlers/cancel_handler.cc
  server/service/handlers/list_jobs_handler.cc
  server/service/handlers/remote_run_handler.cc
  server/service/handlers/report_handler.cc
  server/service/handlers/submit_handler.cc
  server/service/handlers/watch_handler.cc)
find_package(SQLite3 REQUIRED)
target_link_libraries(gnbench_service PUBLIC gnbench_eval gnbench_nav gRPC::grpc++ SQLite::SQLite3
  PRIVATE nlohmann_json::nlohmann_json)
add_executable(gnbench-server server/service/main.cc)
target_link_libraries(gnbench-server PRIVATE gnbench_service gRPC::grpc++_reflection CLI11::CLI11 Threads::Threads)
target_compile_definitions(gnbench-server PRIVATE GNBENCH_DEMO_MAPS_DIR="${CMAKE_SOURCE_DIR}/maps/demo")
add_executable(bench_server server/cli/bench_server.cc)
target_link_libraries(bench_server PRIVATE gnbench_eval gnbench_proto gRPC::grpc++ CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(bench_server PRIVATE GNBENCH_DEMO_MAPS_DIR="${CMAKE_SOURCE_DIR}/maps/demo")
add_dependencies(bench_server gnbench-server)
add_executable(gnbench client/gnbench_client.cc client/formatting.cc)
target_include_directories(gnbench PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(gnbench PRIVATE gnbench_proto gnbench_image CLI11::CLI11 nlohmann_json::nlohmann_json)

# ---- maps/: the generator of the project's own demo area
add_executable(gnbench-make-demo-area maps/make_demo_area.cc)
target_link_libraries(gnbench-make-demo-area PRIVATE gnbench_area CLI11::CLI11
  nlohmann_json::nlohmann_json PkgConfig::MATIO yaml-cpp)

# ---- tests
set(GNBENCH_TEST_ENV
  "GNBENCH_SOURCE_DIR=${CMAKE_SOURCE_DIR};GNBENCH_BINARY_DIR=${CMAKE_BINARY_DIR}")
function(gnbench_test name)
  add_executable(${name} tests/${name}.cc tests/test_support.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${GNBENCH_TEST_ENV}")
endfunction()

gnbench_test(area_test gnbench_area nlohmann_json::nlohmann_json)
gnbench_test(area_bad_input_test gnbench_area nlohmann_json::nlohmann_json PkgConfig::MATIO)
gnbench_test(planner_test gnbench_area)
gnbench_test(demo_area_test gnbench_area)
gnbench_test(maps_cli_test gnbench_area nlohmann_json::nlohmann_json)
add_dependencies(maps_cli_test gnbench-maps)
gnbench_test(sim_test gnbench_sim Threads::Threads)
gnbench_test(render_test gnbench_sim Threads::Threads)
gnbench_test(render_cli_test gnbench_sim)
add_dependencies(render_cli_test gnbench-render)
gnbench_test(eval_test gnbench_eval nlohmann_json::nlohmann_json)
gnbench_test(eval_cli_test nlohmann_json::nlohmann_json)
add_dependencies(eval_cli_test gnbench-eval)
# Parity of the C++ networks with PyTorch: random-weight networks of both profiles exported by
# scripts/nn/export_fixture.py (a CTest fixture), and the committed trained compact weights.
add_test(NAME nn_fixtures_paper COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/nn/export_fixture.py
  --profile paper --out ${CMAKE_BINARY_DIR}/nn_fixtures/paper)
add_test(NAME nn_fixtures_compact COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/nn/export_fixture.py
  --profile compact --out ${CMAKE_BINARY_DIR}/nn_fixtures/compact)
add_test(NAME gln_fixtures_paper COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/nn/export_gln_fixture.py
  --profile paper --out ${CMAKE_BINARY_DIR}/nn_fixtures/gln_paper)
add_test(NAME gln_fixtures_compact COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/nn/export_gln_fixture.py
  --profile compact --out ${CMAKE_BINARY_DIR}/nn_fixtures/gln_compact)
set_tests_properties(nn_fixtures_paper nn_fixtures_compact gln_fixtures_paper gln_fixtures_compact
  PROPERTIES FIXTURES_SETUP nn_fixtures)
gnbench_test(nn_test gnbench_nn ZLIB::ZLIB)
set_tests_properties(nn_test PROPERTIES FIXTURES_REQUIRED nn_fixtures)
gnbench_test(nav_test gnbench_nav)
set_tests_properties(nav_test PROPERTIES FIXTURES_REQUIRED nn_fixtures)
add_test(NAME train_smoke_test COMMAND ${CMAKE_SOURCE_DIR}/tests/train_smoke_test.sh)
set_tests_properties(train_smoke_test PROPERTIES ENVIRONMENT "${GNBENCH_TEST_ENV}")
add_test(NAME compare_reports_test COMMAND ${CMAKE_SOURCE_DIR}/tests/compare_reports_test.sh)
set_tests_properties(compare_reports_test PROPERTIES ENVIRONMENT "${GNBENCH_TEST_ENV}")
gnbench_test(dataset_test gnbench_dataset nlohmann_json::nlohmann_json)
add_dependencies(dataset_test gnbench-dataset)
gnbench_test(service_test gnbench_sim gnbench_proto gRPC::grpc++)
add_dependencies(service_test gnbench-server gnbench)
gnbench_test(benchmark_test gnbench_service gnbench_proto gRPC::grpc++ SQLite::SQLite3)
add_dependencies(benchmark_test gnbench-server gnbench gnbench-eval)
gnbench_test(remote_agent_test gnbench_eval gnbench_proto gRPC::grpc++)
add_dependencies(remote_agent_test gnbench-server)
gnbench_test(security_test gnbench_proto gRPC::grpc++)

# The Python example client's stubs (protoc with Debian's grpc_python_plugin) and its test.
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/proto/gnbench_pb2.py ${CMAKE_BINARY_DIR}/python/proto/gnbench_pb2_grpc.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/python
  COMMAND protobuf::protoc -I ${CMAKE_SOURCE_DIR} --python_out=${CMAKE_BINARY_DIR}/python
    --grpc_out=${CMAKE_BINARY_DIR}/python --plugin=protoc-gen-grpc=${GRPC_PYTHON_PLUGIN}
    ${CMAKE_SOURCE_DIR}/proto/gnbench.proto
  DEPENDS ${CMAKE_SOURCE_DIR}/proto/gnbench.proto)
add_custom_target(python_stubs ALL DEPENDS ${CMAKE_BINARY_DIR}/python/proto/gnbench_pb2.py)
add_test(NAME python_client_test COMMAND ${CMAKE_SOURCE_DIR}/tests/python_client_test.sh)
set_tests_properties(python_client_test PROPERTIES ENVIRONMENT "${GNBENCH_TEST_ENV}")

# An independent gRPC implementation: npm's @grpc/grpc-js, installed into build/node by scripts/test.
find_program(NODE node REQUIRED)
add_test(NAME node_client_test COMMAND ${NODE} ${CMAKE_SOURCE_DIR}/tests/node/client_test.js)
set_tests_properties(node_client_test PROPERTIES ENVIRONMENT
  "${GNBENCH_TEST_ENV};NODE_PATH=${CMAKE_BINARY_DIR}/node/node_modules")
add_dependencies(security_test gnbench-server gnbench)
add_dependencies(demo_area_test gnbench-make-demo-area)
