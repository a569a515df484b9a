# The Python package (python/gnbench, put together in build/python) under Debian's pytest: the
# API checker, the environment against gnbench-eval, bad input.
gnbench_script_test(python_env_test /usr/bin/python3 -m pytest -q -p no:cacheprovider
  ${CMAKE_CURRENT_SOURCE_DIR})

# Under the sanitizers (build-asan, scripts/test --sanitize): the tests that drive the compiled
# core (the environment, VectorEnv's threads, remote.run and the expert bound to the demo
# area; gtl's networks are too slow under ASan) in Debian's Python with the ASan runtime
# preloaded. Leaks are not checked: CPython keeps its own allocations to the end.
if(GNBENCH_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(dir ${CMAKE_CURRENT_SOURCE_DIR})
  gnbench_script_test(python_sanitize_test /usr/bin/python3 -m pytest -q -p no:cacheprovider
    ${dir}/test_env_api.py ${dir}/test_vector.py ${dir}/test_remote.py
    ${dir}/test_equivalence.py -k "not area_3 and not gtl")
  set_property(TEST python_sanitize_test APPEND PROPERTY ENVIRONMENT
    "LD_PRELOAD=${asan_runtime}" "ASAN_OPTIONS=detect_leaks=0"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()
