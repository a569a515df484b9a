# The source tree's layout: modules whose includes run one way, a gRPC layer that is only that.
gnbench_script_test(layout_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.py)
# No source or test file over 500 lines, no function over 80 (tests/layout/sizes_test.py).
gnbench_script_test(sizes_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sizes_test.py)
