# Co-simulation of the kpa_accel top through its registers on the rtl backend's bus, compared
# with the HLS C-sim kernel and the golden model (docs/rtl.md, "The kpa_accel top").
if(NOT KPA_WIP_ACCEL_TB OR NOT TARGET kpa_rtl_accel)
  return()
endif()
# The bus of the rtl backend (sw/driver/rtl_bus.*) is in kpa_driver only when it is built.
get_target_property(_kpa_driver_defs kpa_driver INTERFACE_COMPILE_DEFINITIONS)
if(NOT "KPA_HAVE_RTL_BACKEND=1" IN_LIST _kpa_driver_defs)
  message(WARNING "rtl_accel_test needs the rtl backend in kpa_driver: not built")
  return()
endif()

add_executable(rtl_accel_test rtl_accel_test.cc)
target_link_libraries(rtl_accel_test PRIVATE kpa_driver kpa_hls kpa_golden kpa_testutil
                      GTest::gtest kpa_warnings kpa_root)
gtest_discover_tests(rtl_accel_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 300)
