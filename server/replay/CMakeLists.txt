# server/replay: what an episode's replay is drawn from, its films (cairo frames, H.264 through
# Debian's FFmpeg libraries) and gnbench-eval's offline HTML. Above the judge, below the
# leaderboard and the page; the replay's script and style (assets/) are compiled in.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
file(GLOB replay_assets ${CMAKE_CURRENT_SOURCE_DIR}/assets/*)
set(replay_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cc)
add_custom_command(OUTPUT ${replay_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/assets -DOUT=${replay_assets_cc}
    -DSTRUCT=ReplayAsset -DARRAY=kReplayAssets -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${replay_assets} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake)
add_library(gnbench_replay replay_data.cc film.cc film_frames.cc mp4_encoder.cc offline_html.cc
  ${replay_assets_cc})
target_include_directories(gnbench_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gnbench_replay PUBLIC gnbench_eval gnbench_proto PRIVATE PkgConfig::CAIRO
  PkgConfig::LIBAV)
