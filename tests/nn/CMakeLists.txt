# Parity of the C++ networks with PyTorch: random-weight networks of both profiles exported by
# scripts/nn/export_fixture.py (a CTest fixture), and the committed trained compact weights.
set(py /usr/bin/python3)
set(nn ${PROJECT_SOURCE_DIR}/scripts/nn)
set(fix ${PROJECT_BINARY_DIR}/nn_fixtures)
add_test(NAME nn_fixtures_paper COMMAND ${py} ${nn}/export_fixture.py --profile paper --out ${fix}/paper)
add_test(NAME nn_fixtures_compact COMMAND ${py} ${nn}/export_fixture.py --profile compact
  --out ${fix}/compact)
add_test(NAME gln_fixtures_paper COMMAND ${py} ${nn}/export_gln_fixture.py --profile paper
  --out ${fix}/gln_paper)
add_test(NAME gln_fixtures_compact COMMAND ${py} ${nn}/export_gln_fixture.py --profile compact
  --out ${fix}/gln_compact)
set_tests_properties(nn_fixtures_paper nn_fixtures_compact gln_fixtures_paper gln_fixtures_compact
  PROPERTIES FIXTURES_SETUP nn_fixtures)
gnbench_test(nn_test SOURCES nn_test.cc LIBS gnbench_nn ZLIB::ZLIB)
set_tests_properties(nn_test PROPERTIES FIXTURES_REQUIRED nn_fixtures)
gnbench_script_test(train_smoke_test ${CMAKE_CURRENT_SOURCE_DIR}/train_smoke_test.sh)
