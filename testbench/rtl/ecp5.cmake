# ECP5 forms of two RTL blocks, which only scripts/fpga-report's ECP5 synthesis uses, each on a
# simulation model of its ECP5 primitive, co-simulated against the generic block (docs/rtl.md,
# "Verification"), and their lint:
# - rtl/kpa_ram_ecp5.sv, kpa_ram with OutReg = 1 on DP16KD blocks (KPA_ECP5_EBR), on
#   dp16kd_model.sv;
# - rtl/kpa_mul_ecp5.sv, kpa_mul on a MULT18X18D with its registers (KPA_ECP5_DSP), on
#   mult18x18d_model.sv.

# kpa_ecp5_cosim(BLOCK MODEL): Verilator model Vkpa_BLOCK_ecp5_tb of kpa_BLOCK_ecp5_tb.sv (over
# MODEL, rtl/kpa_BLOCK_ecp5.sv and rtl/kpa_BLOCK.sv) and the test rtl_BLOCK_ecp5_test from
# kpa_BLOCK_ecp5_test.cc; sets KPA_RTL_<BLOCK>_ECP5_SOURCES for the lint tests.
function(kpa_ecp5_cosim block model)
  string(TOUPPER ${block} _up)
  set(_srcs ${PROJECT_SOURCE_DIR}/rtl/kpa_waivers.vlt ${CMAKE_CURRENT_SOURCE_DIR}/${model}
            ${PROJECT_SOURCE_DIR}/rtl/kpa_${block}_ecp5.sv
            ${PROJECT_SOURCE_DIR}/rtl/kpa_${block}.sv)
  set(KPA_RTL_${_up}_ECP5_SOURCES ${_srcs} PARENT_SCOPE)
  set(_lib kpa_rtl_${block}_ecp5)
  kpa_verilated_model(${_lib} TOP kpa_${block}_ecp5_tb PREFIX Vkpa_${block}_ecp5_tb
    SOURCES ${_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/kpa_${block}_ecp5_tb.sv
    ARGS --x-assign unique --x-initial unique)
  add_executable(rtl_${block}_ecp5_test kpa_${block}_ecp5_test.cc)
  target_link_libraries(rtl_${block}_ecp5_test PRIVATE ${_lib} kpa_root GTest::gtest
                        GTest::gtest_main kpa_warnings)
  gtest_discover_tests(rtl_${block}_ecp5_test DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS rtl TIMEOUT 120)
endfunction()

kpa_ecp5_cosim(ram dp16kd_model.sv)
kpa_ecp5_cosim(mul mult18x18d_model.sv)

# Each generic block as its own top with its ECP5 form selected, and each ECP5 form alone.
add_test(NAME rtl_lint_ram_ecp5
  COMMAND ${VERILATOR_BIN} --lint-only -Wall +define+KPA_ECP5_EBR -GOutReg=1'b1
          --top-module kpa_ram ${KPA_RTL_RAM_ECP5_SOURCES})
add_test(NAME rtl_lint_ram_ecp5_alone
  COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module kpa_ram_ecp5
          ${KPA_RTL_RAM_ECP5_SOURCES})
add_test(NAME rtl_lint_mul_ecp5
  COMMAND ${VERILATOR_BIN} --lint-only -Wall +define+KPA_ECP5_DSP --top-module kpa_mul
          ${KPA_RTL_MUL_ECP5_SOURCES})
add_test(NAME rtl_lint_mul_ecp5_alone
  COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module kpa_mul_ecp5 ${KPA_RTL_MUL_ECP5_SOURCES})
set_tests_properties(rtl_lint_ram_ecp5 rtl_lint_ram_ecp5_alone rtl_lint_mul_ecp5
                     rtl_lint_mul_ecp5_alone PROPERTIES LABELS rtl)
