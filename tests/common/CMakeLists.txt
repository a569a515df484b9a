# server/common: angles, file reading, formatting, digests.
gnbench_test(common_test SOURCES common_test.cc LIBS gnbench_common)
