# The map check and the builder's repair loop: drawn areas, and area_3 end to end.
gnbench_test(mapcheck_test SOURCES ../area/drawn_area.cc map_check_test.cc map_repair_test.cc
  LIBS gnbench_mapcheck)
