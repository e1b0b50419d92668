# Co-simulation of the kpa_accel top through its registers on the rtl backend's bus, compared
# with the HLS C-sim kernel and the golden model (docs/rtl.md, "The kpa_accel top").
add_executable(rtl_accel_test rtl_accel_test.cc)
target_link_libraries(rtl_accel_test PRIVATE kpa_driver kpa_hls kpa_golden kpa_testutil
                      GTest::gtest kpa_warnings kpa_root)
gtest_discover_tests(rtl_accel_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 300)
