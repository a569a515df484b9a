cmake_minimum_required(VERSION 3.22)
project(gnbench VERSION 0.1.0 LANGUAGES CXX)
# The version of proto/gnbench.proto's services as clients see them: raised with any change that
# an older client would misread. The server tells it in ListAreas; the Python package refuses a
# server of another one.
set(GNBENCH_PROTOCOL 1)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Every program lands in build/ itself (build/gnbench-eval, build/gnbench-server, ...), whichever
# module folder defines it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The libraries are linked into the Python package's core module (python/) as well.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# scripts/test --sanitize and scripts/fuzz: a build (build-asan/, clang) under ASan and UBSan, its
# code instrumented for libFuzzer's coverage when GNBENCH_FUZZ is on.
option(GNBENCH_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GNBENCH_FUZZ "also build the libFuzzer targets (clang)" OFF)
if(GNBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GNBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GNBENCH_FUZZ needs clang (CXX=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# GCC 12 reports false -Wrestrict positives inside std::string (GCC bug 105329).
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# What the server and its tools need. The tests and examples add their own (GTest, Node.js, the
# Python gRPC plugin) in tests/CMakeLists.txt; -DBUILD_TESTING=OFF builds without them.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
# Debian's mujoco CMake package names a qhull include folder that no package installs; use the
# library and header directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(gnbench_mujoco INTERFACE)
target_link_libraries(gnbench_mujoco INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(gnbench_mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})

include(CTest)

# The modules, each a library of its own folder (its CMakeLists.txt), in dependency order:
#   proto (below) -> area -> sim -> eval (the judge) -> expert -> nn -> nav -> agents -> dataset -> leaderboard -> service -> web
# proto/: the schema shared by the server and its clients (C++ messages and gRPC stubs), generated
# here so that the generated files keep their proto/ prefix (build/proto/gnbench.pb.h).
add_library(gnbench_proto proto/gnbench.proto)
protobuf_generate(TARGET gnbench_proto LANGUAGE cpp IMPORT_DIRS ${PROJECT_SOURCE_DIR}
  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR})
protobuf_generate(TARGET gnbench_proto LANGUAGE grpc GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${PROJECT_SOURCE_DIR} PROTOC_OUT_DIR ${PROJECT_BINARY_DIR})
target_include_directories(gnbench_proto PUBLIC ${PROJECT_BINARY_DIR})
target_link_libraries(gnbench_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
add_subdirectory(server/common)
add_subdirectory(server/area)
add_subdirectory(server/floorgen)
add_subdirectory(server/sim)
add_subdirectory(server/eval)
add_subdirectory(server/expert)
add_subdirectory(server/mapcheck)
add_subdirectory(server/nn)
add_subdirectory(server/nav)
add_subdirectory(server/agents)
add_subdirectory(server/dataset)
add_subdirectory(server/gym)
add_subdirectory(server/replay)
add_subdirectory(server/jobs)
add_subdirectory(server/leaderboard)
add_subdirectory(server/service)
add_subdirectory(server/web)
add_subdirectory(server/workers)
add_subdirectory(server/app)
add_subdirectory(server/cli)
add_subdirectory(client)
add_subdirectory(maps)
add_subdirectory(python)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
