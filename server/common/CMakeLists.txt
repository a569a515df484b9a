# server/common: what every module shares, written once: angles, reading files, numbers as text,
# sha256 digests. It depends on nothing of the project.
find_package(OpenSSL REQUIRED)
add_library(gnbench_common angles.cc digest.cc file_io.cc format.cc)
target_include_directories(gnbench_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_common PRIVATE OpenSSL::Crypto)
