# The blur unit rtl/kpa_blur.sv on its own: its lint test and a Verilator model (MaxWidth 700)
# co-simulated against hls/kpa_blur.h and ORB's blur (docs/rtl.md, "Blur").
set(KPA_RTL_BLUR_SOURCES
  ${KPA_RTL_TABLES_PKG}
  ${PROJECT_SOURCE_DIR}/rtl/kpa_waivers.vlt
  ${PROJECT_SOURCE_DIR}/rtl/kpa_ram.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_blur.sv)
set(KPA_RTL_BLUR_MAX_WIDTH 700)

kpa_verilated_model(kpa_rtl_blur TOP kpa_blur PREFIX Vkpa_blur TRACE
  SOURCES ${KPA_RTL_BLUR_SOURCES}
  ARGS -GMaxWidth=${KPA_RTL_BLUR_MAX_WIDTH} --x-assign unique --x-initial unique)
target_compile_definitions(kpa_rtl_blur PUBLIC KPA_RTL_BLUR_MAX_WIDTH=${KPA_RTL_BLUR_MAX_WIDTH})

add_executable(rtl_blur_test rtl_blur_test.cc)
target_link_libraries(rtl_blur_test PRIVATE kpa_rtl_blur kpa_hls kpa_golden kpa_testutil
                      GTest::gtest kpa_warnings kpa_root)
add_dependencies(rtl_blur_test kpa_tables)
gtest_discover_tests(rtl_blur_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 120)

# Lint at the synthesized size (MaxWidth 1920); verilate() above lints the simulated one.
add_test(NAME rtl_lint_blur
  COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module kpa_blur ${KPA_RTL_BLUR_SOURCES})
set_tests_properties(rtl_lint_blur PROPERTIES LABELS rtl)
