# RTL of the accelerator (docs/rtl.md): the sources of the detection front end, their lint
# test, the Verilator model of kpa_detect that testbench/rtl links; accel.cmake adds the rest.
find_package(verilator 5 REQUIRED HINTS $ENV{VERILATOR_ROOT} /usr/share/verilator)

set(KPA_RTL_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_waivers.vlt
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_ram.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_mul.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_spill.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_fifo.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_raster_pos.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_video_in.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_resize_dda.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_downscale.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_fast_score.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_fast.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_select.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/kpa_detect.sv
  CACHE INTERNAL "SystemVerilog sources of the detection front end, leaves first")

# Candidate memory depth per level of the simulated model: deep enough that no sample image
# overflows it (digits.png has some 30,000 candidates on level 0); the overflow path is tested
# through the run-time capacity port. The synthesized depth is a separate choice (docs/rtl.md).
set(KPA_RTL_CAND_DEPTH 65536 CACHE INTERNAL "CandDepth of the Verilator model")

# kpa_verilated_model(<target> TOP <module> PREFIX <class> [TRACE] SOURCES <files>...
#                      [ARGS <verilator arguments>...]): a static library <target> of
# Verilator's C++ model of <module> (class <class>), verilated with --assert -Wall and ARGS,
# compiled with -O2 (OPT_FAST), with VCD tracing if TRACE. Its include folders are system ones
# for the targets that link it, so that Verilator's headers are not held to the project's
# warning flags, and build-tree ones only: the installed model (kpa_rtl_accel, which the
# installed kpa_driver links) carries Verilator's runtime and needs no header of its own.
# Every model of rtl/ and testbench/rtl/ is made by it.
function(kpa_verilated_model target)
  cmake_parse_arguments(PARSE_ARGV 1 _m "TRACE" "TOP;PREFIX" "SOURCES;ARGS")
  if(NOT _m_TOP OR NOT _m_PREFIX OR NOT _m_SOURCES OR _m_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "kpa_verilated_model(${target}): TOP, PREFIX and SOURCES are needed; "
                        "not understood: ${_m_UNPARSED_ARGUMENTS}")
  endif()
  set(_trace)
  if(_m_TRACE)
    set(_trace TRACE)
  endif()
  add_library(${target} STATIC)
  verilate(${target}
    SOURCES ${_m_SOURCES}
    TOP_MODULE ${_m_TOP}
    PREFIX ${_m_PREFIX}
    ${_trace}
    VERILATOR_ARGS --assert -Wall ${_m_ARGS}
    OPT_FAST -O2)
  get_target_property(_inc ${target} INCLUDE_DIRECTORIES)
  list(TRANSFORM _inc REPLACE "^(.+)$" "$<BUILD_INTERFACE:\\1>")
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_inc}"
                        INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_inc}")
endfunction()

# The model of the front end.
kpa_verilated_model(kpa_rtl_detect TOP kpa_detect PREFIX Vkpa_detect TRACE
  SOURCES ${KPA_RTL_SOURCES}
  ARGS -GCandDepth=${KPA_RTL_CAND_DEPTH} --x-assign unique --x-initial unique)
target_compile_definitions(kpa_rtl_detect PUBLIC KPA_RTL_CAND_DEPTH=${KPA_RTL_CAND_DEPTH})

# Lint: every module as its own top, then the whole front end, under -Wall.
# kpa_detect_synth_top.sv (the top that scripts/fpga-report synthesizes) is linted, not simulated.
add_test(NAME rtl_lint
  COMMAND ${CMAKE_COMMAND} -DVERILATOR=${VERILATOR_BIN}
          "-DSOURCES=${KPA_RTL_SOURCES};${CMAKE_CURRENT_SOURCE_DIR}/kpa_detect_synth_top.sv"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/lint.cmake)
set_tests_properties(rtl_lint PROPERTIES LABELS rtl)

# The generated tables for the RTL (kpa_tables_pkg.sv, kpa_pattern{64,32,_quarter}.memh) must
# exist when verilate() runs, which is at configure time, before kpa_gen_tables is built:
# compile and run the same generator now, with the project's floating-point flags, into
# generated-rtl/. The test rtl_tables_match checks that these files equal the build-time ones.
set(KPA_RTL_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated-rtl)
# The generator's inputs, from the source root: its two sources and the headers they include.
set(_kpa_gen_inputs hls/tools/kpa_gen_tables.cc golden/orb_pattern.cc golden/constants.h
                    golden/orb_pattern.h)
set(_kpa_gen_srcs ${PROJECT_SOURCE_DIR}/hls/tools/kpa_gen_tables.cc
                  ${PROJECT_SOURCE_DIR}/golden/orb_pattern.cc)
list(TRANSFORM _kpa_gen_inputs PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE _kpa_gen_paths)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_kpa_gen_paths})
file(MAKE_DIRECTORY ${KPA_RTL_GENERATED_DIR})
execute_process(
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -O2 -ffp-contract=off -I${PROJECT_SOURCE_DIR}
          ${_kpa_gen_srcs} -o ${KPA_RTL_GENERATED_DIR}/kpa_gen_tables
  RESULT_VARIABLE _kpa_gen_rc)
if(NOT _kpa_gen_rc EQUAL 0)
  message(FATAL_ERROR "compiling kpa_gen_tables for the RTL tables failed")
endif()
# The SHA-256 of the generator's inputs, in sha256sum's format with paths from the source root,
# so that scripts/fpga-report --accel can check that this binary was built from the sources it
# synthesizes (by content: a fresh checkout of the same commit passes).
set(_kpa_gen_sums "")
foreach(_f IN LISTS _kpa_gen_inputs)
  file(SHA256 ${PROJECT_SOURCE_DIR}/${_f} _kpa_sum)
  string(APPEND _kpa_gen_sums "${_kpa_sum}  ${_f}\n")
endforeach()
file(WRITE ${KPA_RTL_GENERATED_DIR}/kpa_gen_tables.sha256 "${_kpa_gen_sums}")
execute_process(
  COMMAND ${KPA_RTL_GENERATED_DIR}/kpa_gen_tables --header ${KPA_RTL_GENERATED_DIR}/kpa_tables.h
          --sv ${KPA_RTL_GENERATED_DIR}/kpa_tables_pkg.sv --memh ${KPA_RTL_GENERATED_DIR}
  RESULT_VARIABLE _kpa_gen_rc)
if(NOT _kpa_gen_rc EQUAL 0)
  message(FATAL_ERROR "kpa_gen_tables failed to write the RTL tables")
endif()
set(KPA_RTL_TABLES_PKG ${KPA_RTL_GENERATED_DIR}/kpa_tables_pkg.sv
    CACHE INTERNAL "The generated table package, for verilate() SOURCES (list it first)")
foreach(_f kpa_tables.h kpa_tables_pkg.sv kpa_pattern64.memh kpa_pattern32.memh
           kpa_pattern_quarter.memh)
  add_test(NAME rtl_tables_match_${_f}
    COMMAND ${CMAKE_COMMAND} -E compare_files ${KPA_RTL_GENERATED_DIR}/${_f}
            ${PROJECT_BINARY_DIR}/generated/${_f})
  set_tests_properties(rtl_tables_match_${_f} PROPERTIES LABELS rtl)
endforeach()

# The description half and the kpa_accel top: their sources, the Verilator model of kpa_accel
# and its lint live in rtl/accel.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/accel.cmake)
