# The describe engine rtl/kpa_describe.sv (moments, angle bin, window blur, rotated BRIEF,
# output record) on its own: its lint test and a Verilator model (kpa_describe_tb: the engine and the pattern
# table it reads) co-simulated against hls::DescribeKeypoint + PackRecord and the golden model
# (docs/rtl.md, "Describe engine").

# Waivers first, then the generated package, then the modules, leaves first.
set(KPA_RTL_DESCRIBE_SOURCES
  ${PROJECT_SOURCE_DIR}/rtl/kpa_waivers.vlt
  ${KPA_RTL_TABLES_PKG}
  ${PROJECT_SOURCE_DIR}/rtl/kpa_ram.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_fifo.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_describe_fetch.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_describe_bin.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_blur.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_describe_blur.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_describe_brief.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_describe_pattern.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_describe.sv)

# The pattern tables next to the package (rtl/CMakeLists.txt writes them at configure time).
get_filename_component(_kpa_rtl_gen_dir ${KPA_RTL_TABLES_PKG} DIRECTORY)

kpa_verilated_model(kpa_rtl_describe TOP kpa_describe_tb PREFIX Vkpa_describe TRACE
  SOURCES ${KPA_RTL_DESCRIBE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/kpa_describe_tb.sv
  ARGS --x-assign unique --x-initial unique
       -GPatternFileQuarter=\"${_kpa_rtl_gen_dir}/kpa_pattern_quarter.memh\"
       -GPatternFile64=\"${_kpa_rtl_gen_dir}/kpa_pattern64.memh\"
       -GPatternFile32=\"${_kpa_rtl_gen_dir}/kpa_pattern32.memh\")

add_executable(rtl_describe_test rtl_describe_test.cc)
target_link_libraries(rtl_describe_test PRIVATE kpa_rtl_describe kpa_hls kpa_golden kpa_testutil
                      GTest::gtest kpa_warnings kpa_root)
gtest_discover_tests(rtl_describe_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 120)

# Lint: every module of the engine as its own top under -Wall, with all the sources
# (rtl/lint.cmake cannot take the package: it lints every .sv file as a top).
foreach(_top kpa_describe kpa_describe_fetch kpa_describe_bin kpa_describe_blur
             kpa_describe_brief kpa_describe_pattern)
  string(REPLACE "kpa_describe" "rtl_lint_describe" _name ${_top})
  add_test(NAME ${_name}
    COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module ${_top} ${KPA_RTL_DESCRIBE_SOURCES})
  set_tests_properties(${_name} PROPERTIES LABELS rtl)
endforeach()
