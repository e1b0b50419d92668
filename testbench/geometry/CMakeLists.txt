# Two-view geometry tests on synthetic correspondences.
add_executable(geometry_test geometry_test.cc)
target_link_libraries(geometry_test PRIVATE kpa_geometry GTest::gtest_main kpa_warnings)
gtest_discover_tests(geometry_test DISCOVERY_TIMEOUT 60)
