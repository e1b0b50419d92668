# Tests of the kpaccel CLI (running the built binary) and of what it writes (backend, YAML).

# kpaccel over kpa_driver_l4: its rtl backend is the build of 4 levels (kpa_rtl_accel_l4), a
# device with fewer levels than the contract's 8, whose refusal cli_test sees every command give.
# Not installed.
add_executable(kpaccel_l4)
target_link_libraries(kpaccel_l4 PRIVATE kpa_cli kpa_driver_l4)

add_executable(cli_test cli_test.cc)
target_link_libraries(cli_test PRIVATE kpa_io kpa_golden kpa_testutil GTest::gtest_main
                      kpa_warnings)
target_compile_definitions(cli_test PRIVATE KPACCEL_BINARY="$<TARGET_FILE:kpaccel>"
                                            KPACCEL_L4_BINARY="$<TARGET_FILE:kpaccel_l4>")
add_dependencies(cli_test kpaccel kpaccel_l4)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60)

add_executable(detect_file_test detect_file_test.cc)
target_link_libraries(detect_file_test PRIVATE kpa_io kpa_driver kpa_golden kpa_testutil
                      GTest::gtest_main kpa_warnings)
gtest_discover_tests(detect_file_test DISCOVERY_TIMEOUT 60)

# The README's "Try it without a camera" lines, run as written (scripts/readme-commands).
add_test(NAME readme_try_it COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/readme-commands
         ${PROJECT_SOURCE_DIR}/README.md $<TARGET_FILE_DIR:kpaccel>)
set_tests_properties(readme_try_it PROPERTIES TIMEOUT 600)
