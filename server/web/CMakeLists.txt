# server/web: the leaderboard's web page and its JSON API (cpp-httplib, Debian's libcpp-httplib-dev).
file(GLOB web_assets ${CMAKE_CURRENT_SOURCE_DIR}/assets/*)
set(web_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc)
add_custom_command(OUTPUT ${web_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/assets -DOUT=${web_assets_cc}
    -DSTRUCT=WebAsset -DARRAY=kWebAssets -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${web_assets} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(gnbench_web web_server.cc web_replay.cc http_replies.cc guarded_server.cc ${web_assets_cc})
target_include_directories(gnbench_web PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_web PUBLIC gnbench_submissions PRIVATE gnbench_replay
  PkgConfig::HTTPLIB Threads::Threads)
