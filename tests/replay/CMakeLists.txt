# server/replay: replays' data, films (checked with ffprobe) and the offline HTML.
gnbench_test(replay_test SOURCES replay_test.cc LIBS gnbench_replay gnbench_episode_codec
  gnbench_expert)
