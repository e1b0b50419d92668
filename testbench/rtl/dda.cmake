# The tap DDA rtl/kpa_resize_dda.sv on its own: a Verilator model co-simulated against the tap
# rule of hls/kpa_pyramid.h (hls::ResizeTapOf) on sizes beyond ORB's level chains (docs/rtl.md,
# "rtl_dda_test"). Its lint is part of rtl_lint (kpa_detect instantiates it).
kpa_verilated_model(kpa_rtl_dda TOP kpa_resize_dda PREFIX Vkpa_resize_dda
  SOURCES ${PROJECT_SOURCE_DIR}/rtl/kpa_waivers.vlt ${PROJECT_SOURCE_DIR}/rtl/kpa_resize_dda.sv
  ARGS --x-assign unique --x-initial unique)

add_executable(rtl_dda_test rtl_dda_test.cc)
target_link_libraries(rtl_dda_test PRIVATE kpa_rtl_dda kpa_hls kpa_root GTest::gtest
                      GTest::gtest_main kpa_warnings)
gtest_discover_tests(rtl_dda_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 120)
