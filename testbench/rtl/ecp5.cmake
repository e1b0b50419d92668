# ECP5 forms of two RTL blocks, each on a model of its ECP5 primitive against the generic block.
# rtl/kpa_ram_ecp5.sv (the DP16KD form of kpa_ram with OutReg = 1, which only scripts/fpga-report's
# ECP5 synthesis uses) on the DP16KD model dp16kd_model.sv, co-simulated against the generic
# kpa_ram (docs/rtl.md, "FPGA figures"), and its lint, with kpa_ram under KPA_ECP5_EBR.
set(KPA_RTL_RAM_ECP5_SOURCES
  ${PROJECT_SOURCE_DIR}/rtl/kpa_waivers.vlt
  ${CMAKE_CURRENT_SOURCE_DIR}/dp16kd_model.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_ram_ecp5.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_ram.sv)

add_library(kpa_rtl_ram_ecp5 STATIC)
verilate(kpa_rtl_ram_ecp5
  SOURCES ${KPA_RTL_RAM_ECP5_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/kpa_ram_ecp5_tb.sv
  TOP_MODULE kpa_ram_ecp5_tb
  PREFIX Vkpa_ram_ecp5_tb
  VERILATOR_ARGS --assert -Wall --x-assign unique --x-initial unique
  OPT_FAST -O2)
get_target_property(_kpa_rtl_ram_ecp5_inc kpa_rtl_ram_ecp5 INCLUDE_DIRECTORIES)
set_target_properties(kpa_rtl_ram_ecp5 PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES
                      "${_kpa_rtl_ram_ecp5_inc}")

add_executable(rtl_ram_ecp5_test kpa_ram_ecp5_test.cc)
target_link_libraries(rtl_ram_ecp5_test PRIVATE kpa_rtl_ram_ecp5 GTest::gtest GTest::gtest_main
                      kpa_warnings)
gtest_discover_tests(rtl_ram_ecp5_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 120)

# kpa_ram as its own top with the ECP5 form selected (OutReg = 1), and kpa_ram_ecp5 alone.
add_test(NAME rtl_lint_ram_ecp5
  COMMAND ${VERILATOR_BIN} --lint-only -Wall +define+KPA_ECP5_EBR -GOutReg=1'b1
          --top-module kpa_ram ${KPA_RTL_RAM_ECP5_SOURCES})
add_test(NAME rtl_lint_ram_ecp5_alone
  COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module kpa_ram_ecp5
          ${KPA_RTL_RAM_ECP5_SOURCES})
set_tests_properties(rtl_lint_ram_ecp5 rtl_lint_ram_ecp5_alone PROPERTIES LABELS rtl)

# rtl/kpa_mul_ecp5.sv (kpa_mul on a MULT18X18D with its input and output registers, which only
# the ECP5 synthesis uses) on the MULT18X18D model mult18x18d_model.sv, against kpa_mul.
set(KPA_RTL_MUL_ECP5_SOURCES
  ${PROJECT_SOURCE_DIR}/rtl/kpa_waivers.vlt
  ${CMAKE_CURRENT_SOURCE_DIR}/mult18x18d_model.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_mul_ecp5.sv
  ${PROJECT_SOURCE_DIR}/rtl/kpa_mul.sv)

add_library(kpa_rtl_mul_ecp5 STATIC)
verilate(kpa_rtl_mul_ecp5
  SOURCES ${KPA_RTL_MUL_ECP5_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/kpa_mul_ecp5_tb.sv
  TOP_MODULE kpa_mul_ecp5_tb
  PREFIX Vkpa_mul_ecp5_tb
  VERILATOR_ARGS --assert -Wall --x-assign unique --x-initial unique
  OPT_FAST -O2)
get_target_property(_kpa_rtl_mul_ecp5_inc kpa_rtl_mul_ecp5 INCLUDE_DIRECTORIES)
set_target_properties(kpa_rtl_mul_ecp5 PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES
                      "${_kpa_rtl_mul_ecp5_inc}")

add_executable(rtl_mul_ecp5_test kpa_mul_ecp5_test.cc)
target_link_libraries(rtl_mul_ecp5_test PRIVATE kpa_rtl_mul_ecp5 GTest::gtest GTest::gtest_main
                      kpa_warnings)
gtest_discover_tests(rtl_mul_ecp5_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rtl TIMEOUT 120)

add_test(NAME rtl_lint_mul_ecp5
  COMMAND ${VERILATOR_BIN} --lint-only -Wall +define+KPA_ECP5_DSP --top-module kpa_mul
          ${KPA_RTL_MUL_ECP5_SOURCES})
add_test(NAME rtl_lint_mul_ecp5_alone
  COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module kpa_mul_ecp5 ${KPA_RTL_MUL_ECP5_SOURCES})
set_tests_properties(rtl_lint_mul_ecp5 rtl_lint_mul_ecp5_alone PROPERTIES LABELS rtl)
