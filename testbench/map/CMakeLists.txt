# Localization tests: the map file, map building, filtering, localization on a 300-frame
# synthetic sequence, bad inputs; the localization benchmark and the trajectory plot.
add_library(kpa_map_sequence STATIC sequence.cc)
target_link_libraries(kpa_map_sequence PUBLIC kpa_map kpa_scene kpa_driver ${OpenCV_LIBS}
                      PRIVATE kpa_warnings)
foreach(t map_file_test pnp_test filter_test)
  add_executable(${t} ${t}.cc)
  target_link_libraries(${t} PRIVATE kpa_map GTest::gtest_main kpa_warnings)
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
endforeach()
# One process for every case: the 300 frames are rendered and detected once.
add_executable(map_sequence_test sequence_test.cc)
target_link_libraries(map_sequence_test PRIVATE kpa_map_sequence GTest::gtest_main kpa_warnings)
add_test(NAME map_sequence_test COMMAND map_sequence_test)
set_tests_properties(map_sequence_test PROPERTIES TIMEOUT 600)
add_executable(map_cli_test map_cli_test.cc)
target_link_libraries(map_cli_test PRIVATE kpa_map_sequence GTest::gtest_main kpa_warnings)
target_compile_definitions(map_cli_test PRIVATE KPA_BINARY="$<TARGET_FILE:kpaccel>")
add_dependencies(map_cli_test kpaccel)
add_test(NAME map_cli_test COMMAND map_cli_test)
set_tests_properties(map_cli_test PROPERTIES TIMEOUT 600)
# Benchmark (make bench): matching + PnP frames per second on a 1,000-point map.
add_executable(map_bench map_bench.cc)
target_link_libraries(map_bench PRIVATE kpa_map_sequence benchmark::benchmark kpa_warnings)
add_dependencies(benchmarks map_bench)
# The trajectory figure of docs/localization.md (not a test).
add_executable(trajectory_plot trajectory_plot.cc)
target_link_libraries(trajectory_plot PRIVATE kpa_map_sequence kpa_warnings)
