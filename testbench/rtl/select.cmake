# kpa_select (one level's candidate memory, histogram, floor and cut-off) on its own: a Verilator
# model co-simulated against ORB's tie-inclusive best n on candidate streams made to step the
# floor often, with increments in the cycles of its steps (docs/rtl.md, "rtl_select_test").
# Its lint is part of rtl_lint (kpa_detect instantiates it).
kpa_verilated_model(kpa_rtl_select TOP kpa_select PREFIX Vkpa_select
  SOURCES ${PROJECT_SOURCE_DIR}/rtl/kpa_waivers.vlt ${PROJECT_SOURCE_DIR}/rtl/kpa_ram.sv
          ${PROJECT_SOURCE_DIR}/rtl/kpa_select.sv
  ARGS -GCandDepth=1024 --x-assign unique --x-initial unique)

add_executable(rtl_select_test rtl_select_test.cc)
target_link_libraries(rtl_select_test PRIVATE kpa_rtl_select kpa_root GTest::gtest
                      GTest::gtest_main kpa_warnings)
gtest_discover_tests(rtl_select_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 120)
