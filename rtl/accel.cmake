# The kpa_accel top (docs/rtl.md, "The kpa_accel top"): the register map package made at
# configure time, the source list of the whole accelerator, its Verilator model
# (kpa_rtl_accel, Vkpa_accel) and its lint. Included by rtl/CMakeLists.txt.
# The register map package (kpa_regmap_pkg) must exist when verilate() runs, at configure time,
# before the build-time target kpa_regmap (sw/driver) has made it: run the same generator now
# into generated-rtl/. The test rtl_regmap_pkg_match checks it equals the build-time one.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_kpa_regmap_inputs ${PROJECT_SOURCE_DIR}/rtl/kpa_regmap.json
    ${PROJECT_SOURCE_DIR}/scripts/kpa_regmap.py ${PROJECT_SOURCE_DIR}/golden/constants.h)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_kpa_regmap_inputs})
set(KPA_RTL_REGMAP_PKG ${KPA_RTL_GENERATED_DIR}/kpa_regmap_pkg.sv)
execute_process(
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/kpa_regmap.py
          --table ${PROJECT_SOURCE_DIR}/rtl/kpa_regmap.json
          --constants ${PROJECT_SOURCE_DIR}/golden/constants.h --sv-package ${KPA_RTL_REGMAP_PKG}
  RESULT_VARIABLE _kpa_regmap_rc)
if(NOT _kpa_regmap_rc EQUAL 0)
  message(FATAL_ERROR "scripts/kpa_regmap.py failed to write ${KPA_RTL_REGMAP_PKG}")
endif()
add_test(NAME rtl_regmap_pkg_match
  COMMAND ${CMAKE_COMMAND} -E compare_files ${KPA_RTL_REGMAP_PKG}
          ${PROJECT_BINARY_DIR}/generated/kpa_regmap_pkg.sv)
set_tests_properties(rtl_regmap_pkg_match PROPERTIES LABELS rtl)

# The sources of the whole accelerator, packages first.
file(GLOB _kpa_describe_parts ${CMAKE_CURRENT_SOURCE_DIR}/kpa_describe_*.sv)
set(_kpa_accel_units ${CMAKE_CURRENT_SOURCE_DIR}/kpa_blur.sv ${_kpa_describe_parts}
    ${CMAKE_CURRENT_SOURCE_DIR}/kpa_describe.sv)
# The one waiver file (rtl/kpa_waivers.vlt, the first of KPA_RTL_SOURCES) goes first.
set(_kpa_front_sources ${KPA_RTL_SOURCES})
list(REMOVE_ITEM _kpa_front_sources ${CMAKE_CURRENT_SOURCE_DIR}/kpa_waivers.vlt)
set(KPA_RTL_ACCEL_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_waivers.vlt
  ${KPA_RTL_TABLES_PKG}
  ${KPA_RTL_REGMAP_PKG}
  ${_kpa_front_sources}
  ${_kpa_accel_units}
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_mem_writer_packer.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_mem_writer_burst.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_accel_rd_split.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_mem_writer.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_frame_reader.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_ram_fifo.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_regs.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_accel.sv
  CACHE INTERNAL "SystemVerilog sources of the kpa_accel top, waivers and packages first")

# A model of the top with `levels` level units (MaxLevels): MaxWidth 1920, MaxHeight 1080 (the
# rtl backend serves 1080p frames), the candidate depth of the detect model, the generated
# pattern files by absolute path. Its class is Vkpa_accel whatever the levels, so that the rtl
# backend (sw/driver) compiles against either: link one of them into a binary, not both.
function(kpa_accel_model target levels)
  kpa_verilated_model(${target} TOP kpa_accel PREFIX Vkpa_accel TRACE
    SOURCES ${KPA_RTL_ACCEL_SOURCES}
    ARGS -GMaxWidth=1920 -GMaxHeight=1080 -GMaxLevels=${levels} -GCandDepth=${KPA_RTL_CAND_DEPTH}
         -GPatternFileQuarter=\"${KPA_RTL_GENERATED_DIR}/kpa_pattern_quarter.memh\"
         -GPatternFile64=\"${KPA_RTL_GENERATED_DIR}/kpa_pattern64.memh\"
         -GPatternFile32=\"${KPA_RTL_GENERATED_DIR}/kpa_pattern32.memh\")
  target_compile_definitions(${target} PUBLIC KPA_RTL_CAND_DEPTH=${KPA_RTL_CAND_DEPTH})
endfunction()
# The design's configuration, 8 levels: the rtl backend's model.
kpa_accel_model(kpa_rtl_accel 8)
# A build of 4 levels, which fits the Zynq-7020 (docs/rtl.md, "Builds of fewer levels"), for
# testbench/driver's rtl_levels_test.
kpa_accel_model(kpa_rtl_accel_l4 4)

# Lint of the top with everything it instantiates, at the synthesized parameters, and at
# every other level count a build may have.
add_test(NAME rtl_lint_accel
  COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module kpa_accel
          ${KPA_RTL_ACCEL_SOURCES})
set_tests_properties(rtl_lint_accel PROPERTIES LABELS rtl)
foreach(_levels 1 2 3 4 5 6 7)
  add_test(NAME rtl_lint_accel_levels_${_levels}
    COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module kpa_accel -GMaxLevels=${_levels}
            ${KPA_RTL_ACCEL_SOURCES})
  set_tests_properties(rtl_lint_accel_levels_${_levels} PROPERTIES LABELS rtl)
endforeach()

# The pin-reducing wrapper that `scripts/fpga-report --accel --quick` places and routes.
add_test(NAME rtl_lint_accel_synth_top
  COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module kpa_accel_synth_top
          ${KPA_RTL_ACCEL_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/kpa_accel_synth_top.sv)
set_tests_properties(rtl_lint_accel_synth_top PROPERTIES LABELS rtl)
