# The tests, one folder per module (tests/area for server/area, ...). Each folder's CMakeLists.txt
# builds its test programs with gnbench_test(NAME SOURCES... LIBS ...).
find_package(GTest REQUIRED)
set(GNBENCH_TEST_ENV
  "GNBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};GNBENCH_BINARY_DIR=${PROJECT_BINARY_DIR}")

add_library(gnbench_test_support STATIC support/test_support.cc)
target_include_directories(gnbench_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_test_support PUBLIC GTest::gtest)

# gnbench_test(NAME SOURCES a.cc b.cc LIBS lib...): one GoogleTest program, one CTest test.
function(gnbench_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} gnbench_test_support GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${GNBENCH_TEST_ENV}")
endfunction()

# A script test: NAME, then the command.
function(gnbench_script_test name)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${GNBENCH_TEST_ENV}")
endfunction()

add_subdirectory(common)
add_subdirectory(area)
add_subdirectory(floorgen)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(expert)
add_subdirectory(mapcheck)
add_subdirectory(agents)
add_subdirectory(nn)
add_subdirectory(nav)
add_subdirectory(dataset)
add_subdirectory(replay)
add_subdirectory(jobs)
add_subdirectory(leaderboard)
add_subdirectory(service)
add_subdirectory(client)
add_subdirectory(web)
add_subdirectory(layout)
add_subdirectory(scripts)
add_subdirectory(docs)
add_subdirectory(fuzz)
add_subdirectory(slurm)
add_subdirectory(python)
