# HLS kernels, C-simulation build (docs/hls.md).
#
# kpa_gen_tables (a host program) writes the tables every layer needs from golden/constants.h
# and golden/orb_pattern.h into ${PROJECT_BINARY_DIR}/generated/ at build time:
#   kpa_tables.h (C++, for the kernels), kpa_tables_pkg.sv and kpa_pattern{64,32,_quarter}.memh
#   (for rtl/; targets that need them depend on kpa_tables). The generator fails the build if
#   the rotated patterns lack the quarter-turn symmetry the hardware relies on; the test
#   kpa_gen_tables_self_test shows that its proof rejects tables without it.
# kpa_hls: the kernels and the top compiled natively for C-simulation.

set(KPA_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
set(KPA_TABLES_HEADER ${KPA_GENERATED_DIR}/kpa_tables.h)
set(KPA_TABLES_SV ${KPA_GENERATED_DIR}/kpa_tables_pkg.sv PARENT_SCOPE)
set(KPA_TABLES_MEMH_DIR ${KPA_GENERATED_DIR} PARENT_SCOPE)

add_executable(kpa_gen_tables tools/kpa_gen_tables.cc ${PROJECT_SOURCE_DIR}/golden/orb_pattern.cc)
target_link_libraries(kpa_gen_tables PRIVATE kpa_root kpa_warnings)

add_custom_command(
  OUTPUT ${KPA_TABLES_HEADER} ${KPA_GENERATED_DIR}/kpa_tables_pkg.sv
         ${KPA_GENERATED_DIR}/kpa_pattern64.memh ${KPA_GENERATED_DIR}/kpa_pattern32.memh
         ${KPA_GENERATED_DIR}/kpa_pattern_quarter.memh
  COMMAND ${CMAKE_COMMAND} -E make_directory ${KPA_GENERATED_DIR}
  COMMAND kpa_gen_tables --header ${KPA_TABLES_HEADER}
          --sv ${KPA_GENERATED_DIR}/kpa_tables_pkg.sv --memh ${KPA_GENERATED_DIR}
  DEPENDS kpa_gen_tables
  COMMENT "Generating the accelerator tables (kpa_gen_tables)")
add_custom_target(kpa_tables DEPENDS ${KPA_TABLES_HEADER})
add_test(NAME kpa_gen_tables_self_test COMMAND kpa_gen_tables --self-test)

add_library(kpa_hls kpa_top.cc ${KPA_TABLES_HEADER})
add_dependencies(kpa_hls kpa_tables)
target_link_libraries(kpa_hls PUBLIC kpa_root PRIVATE $<BUILD_INTERFACE:kpa_warnings>)
# The kernels carry HLS pragmas the native compiler does not know and loop labels that only
# HLS reports use.
target_compile_options(kpa_hls PUBLIC -Wno-unknown-pragmas -Wno-unused-label)
