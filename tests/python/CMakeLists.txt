# The Python package (python/gnbench, put together in build/python) under Debian's pytest: the
# API checker, the environment against gnbench-eval, bad input.
gnbench_script_test(python_env_test /usr/bin/python3 -m pytest -q -p no:cacheprovider
  ${CMAKE_CURRENT_SOURCE_DIR})
