# python/: the gnbench Python package, put together in build/python/gnbench: the pure-Python
# modules of python/gnbench, the compiled core (_core, core.cc over server/gym), the demo area and
# the committed compact networks. PYTHONPATH=build/python python3 -c 'import gnbench' works after
# the build; build/python/pyproject.toml installs it as it is (pip install --no-build-isolation).
# Debian's Python (the one whose numpy and torch the package uses), not another on the PATH.
if(EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
set(pkg ${PROJECT_BINARY_DIR}/python/gnbench)
# Under the sanitizers without pybind11's extras: its link-time optimisation discards the
# coverage counters' constructors that libFuzzer's instrumentation refers to (a link error).
if(GNBENCH_SANITIZE)
  set(core_extras NO_EXTRAS)
endif()
pybind11_add_module(gnbench_core ${core_extras} core.cc remote_stream.cc)
set_target_properties(gnbench_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${pkg})
target_link_libraries(gnbench_core PRIVATE gnbench_gym gnbench_proto)

file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gnbench/*.py)
file(GLOB demo_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/maps/demo/*)
file(GLOB model_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/compact/*.gnw
  ${PROJECT_SOURCE_DIR}/models/compact/manifest.json)
list(FILTER model_files EXCLUDE REGEX "fixture")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.py.in ${pkg}/_version.py @ONLY)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml.in
  ${PROJECT_BINARY_DIR}/python/pyproject.toml @ONLY)
add_custom_command(OUTPUT ${pkg}/.copied
  COMMAND ${CMAKE_COMMAND} -E make_directory ${pkg}/data/maps/demo ${pkg}/data/models
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${py_sources} ${pkg}/
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${demo_files} ${pkg}/data/maps/demo/
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${model_files} ${pkg}/data/models/
  COMMAND ${CMAKE_COMMAND} -E touch ${pkg}/.copied
  DEPENDS ${py_sources} ${demo_files} ${model_files}
  COMMENT "the gnbench Python package in build/python/gnbench")
# The gRPC stubs inside the package (gnbench._proto), with Debian's grpc_python_plugin; the
# service module imports its messages relatively.
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(stubs ${pkg}/_proto)
add_custom_command(OUTPUT ${stubs}/gnbench_pb2.py ${stubs}/gnbench_pb2_grpc.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stubs}
  COMMAND protobuf::protoc -I ${PROJECT_SOURCE_DIR}/proto --python_out=${stubs} --grpc_out=${stubs}
    --plugin=protoc-gen-grpc=${GRPC_PYTHON_PLUGIN} ${PROJECT_SOURCE_DIR}/proto/gnbench.proto
  COMMAND sed -i "s/^import gnbench_pb2 as/from . import gnbench_pb2 as/" ${stubs}/gnbench_pb2_grpc.py
  COMMAND ${CMAKE_COMMAND} -E touch ${stubs}/__init__.py
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/gnbench.proto
  COMMENT "the gRPC stubs in build/python/gnbench/_proto")
add_custom_target(gnbench_python ALL DEPENDS ${pkg}/.copied ${stubs}/gnbench_pb2_grpc.py
  gnbench_core)
