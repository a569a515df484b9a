# The clients' tests: the Python example agent (stubs made with Debian's grpc_python_plugin) and an
# independent gRPC implementation (npm's @grpc/grpc-js, installed into build/node by scripts/test).
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(py_out ${PROJECT_BINARY_DIR}/python)
add_custom_command(OUTPUT ${py_out}/proto/gnbench_pb2.py ${py_out}/proto/gnbench_pb2_grpc.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${py_out}
  COMMAND protobuf::protoc -I ${PROJECT_SOURCE_DIR} --python_out=${py_out} --grpc_out=${py_out}
    --plugin=protoc-gen-grpc=${GRPC_PYTHON_PLUGIN} ${PROJECT_SOURCE_DIR}/proto/gnbench.proto
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/gnbench.proto)
add_custom_target(python_stubs ALL DEPENDS ${py_out}/proto/gnbench_pb2.py)
gnbench_script_test(python_client_test ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.sh)
# The README tour (tests/docs) regenerates build/python with client/python/generate.sh.
set_tests_properties(python_client_test PROPERTIES RESOURCE_LOCK python_stubs)

find_program(NODE node REQUIRED)
add_test(NAME node_client_test COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/node/client_test.js)
set_tests_properties(node_client_test PROPERTIES ENVIRONMENT
  "${GNBENCH_TEST_ENV};NODE_PATH=${PROJECT_BINARY_DIR}/node/node_modules")
