# The source tree's layout: modules whose includes run one way, a gRPC layer that is only that.
gnbench_script_test(layout_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.py)
