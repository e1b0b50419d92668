# The register-level driver (sw/driver/device.h) and the backends through it: bit-exact
# against the golden model on the golden, csim and mmio (file-backed C-sim register model)
# backends, back-to-back and reprogrammed frames, the failure cases, the register map table.
add_executable(driver_test driver_test.cc)
# kpa_hls for its compile options: the model's headers carry the kernels' loop labels.
target_link_libraries(driver_test PRIVATE kpa_driver kpa_hls kpa_golden kpa_testutil
                      GTest::gtest_main kpa_warnings)
target_compile_definitions(driver_test PRIVATE KPACCEL_BINARY="$<TARGET_FILE:kpaccel>")
add_dependencies(driver_test kpaccel)
gtest_discover_tests(driver_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS driver TIMEOUT 600)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME regmap_doc_up_to_date
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/kpa_regmap.py
                 --table ${PROJECT_SOURCE_DIR}/rtl/kpa_regmap.json
                 --constants ${PROJECT_SOURCE_DIR}/golden/constants.h
                 --check-markdown ${PROJECT_SOURCE_DIR}/docs/register-map.md)
set_tests_properties(regmap_doc_up_to_date PROPERTIES LABELS driver)

# The generated RTL package lints clean (-Wno-UNUSEDPARAM: the harness decodes only a few of
# the package's many constants; the RTL top will use them all).
find_program(KPA_VERILATOR_BIN verilator)
if(KPA_VERILATOR_BIN)
  add_test(NAME regmap_sv_package_lints
           COMMAND ${KPA_VERILATOR_BIN} --lint-only -Wall -Wno-UNUSEDPARAM
                   ${PROJECT_BINARY_DIR}/generated/kpa_regmap_pkg.sv
                   ${CMAKE_CURRENT_SOURCE_DIR}/kpa_regmap_lint_top.sv)
  set_tests_properties(regmap_sv_package_lints PROPERTIES LABELS driver)
endif()

# The rtl backend on the Verilator model of kpa_accel: its memory model,
# bit-exact frames under random traffic, the failure cases, the CLI; and its benchmark.
add_executable(rtl_driver_test rtl_driver_test.cc)
target_link_libraries(rtl_driver_test PRIVATE kpa_driver kpa_hls kpa_golden kpa_testutil
                      GTest::gtest_main kpa_warnings)
target_compile_definitions(rtl_driver_test PRIVATE KPACCEL_BINARY="$<TARGET_FILE:kpaccel>")
add_dependencies(rtl_driver_test kpaccel)
gtest_discover_tests(rtl_driver_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 900)

# The build of 4 levels (kpa_rtl_accel_l4) under the driver: its refusals, the registers of the
# levels it does not have, bit-exact frames of up to 4 levels. kpa_driver_l4, not kpa_driver:
# the two models are one class.
add_executable(rtl_levels_test rtl_levels_test.cc)
target_link_libraries(rtl_levels_test PRIVATE kpa_driver_l4 kpa_hls kpa_golden kpa_testutil
                      GTest::gtest_main kpa_warnings)
gtest_discover_tests(rtl_levels_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 600)

# Cycles, traffic and frames per second (not a test; docs/driver.md, "rtl backend").
add_executable(rtl_accel_bench rtl_accel_bench.cc)
target_link_libraries(rtl_accel_bench PRIVATE kpa_driver kpa_hls kpa_golden kpa_testutil
                      kpa_warnings ${OpenCV_LIBS})
target_compile_definitions(rtl_accel_bench PRIVATE
                           KPA_FPGA_SUMMARY="${PROJECT_SOURCE_DIR}/docs/results/fpga-summary.json")
add_dependencies(benchmarks rtl_accel_bench)
