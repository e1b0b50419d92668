# Tests of the kpaccel CLI (running the built binary) and of what it writes (backend, YAML).
add_executable(cli_test cli_test.cc)
target_link_libraries(cli_test PRIVATE kpa_io kpa_golden kpa_testutil GTest::gtest_main
                      kpa_warnings)
target_compile_definitions(cli_test PRIVATE KPACCEL_BINARY="$<TARGET_FILE:kpaccel>")
add_dependencies(cli_test kpaccel)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60)

add_executable(detect_file_test detect_file_test.cc)
target_link_libraries(detect_file_test PRIVATE kpa_io kpa_driver kpa_golden kpa_testutil
                      GTest::gtest_main kpa_warnings)
gtest_discover_tests(detect_file_test DISCOVERY_TIMEOUT 60)
