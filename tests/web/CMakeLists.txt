# The leaderboard's web page in a real browser: Debian's chromium driven by python3-selenium and
# chromium-driver, against a real gnbench-server (tests/web/browser_test.py).
gnbench_script_test(browser_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py)
set_tests_properties(browser_test PROPERTIES RESOURCE_LOCK python_stubs)
# Replays, the failure gallery, films (ffprobe) and the offline HTML (tests/web/replay_test.py).
gnbench_script_test(replay_browser_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py)
set_tests_properties(replay_browser_test PROPERTIES RESOURCE_LOCK python_stubs)
