# kpa_driver: the Backend interface and its registry (backend.cc), the register-level driver
# (device.cc) over a register/memory Bus, the memory-mapped bus (mapped_bus.cc), the C-sim
# register model (register_model.cc) and the backends; kpa_driver_core is all of it but the
# registry and the rtl backend.
#
# The register map: rtl/kpa_regmap.json is the one table; scripts/kpa_regmap.py makes the
# driver header and the RTL package from it at build time (build/generated/), and
# docs/register-map.md (checked by the test regmap_doc_up_to_date).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(KPA_REGMAP_TABLE ${PROJECT_SOURCE_DIR}/rtl/kpa_regmap.json)
set(KPA_REGMAP_TOOL ${PROJECT_SOURCE_DIR}/scripts/kpa_regmap.py)
set(KPA_REGMAP_HEADER ${PROJECT_BINARY_DIR}/generated/kpa_regmap.h)
set(KPA_REGMAP_SV ${PROJECT_BINARY_DIR}/generated/kpa_regmap_pkg.sv)
add_custom_command(
  OUTPUT ${KPA_REGMAP_HEADER} ${KPA_REGMAP_SV}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated
  COMMAND Python3::Interpreter ${KPA_REGMAP_TOOL} --table ${KPA_REGMAP_TABLE}
          --constants ${PROJECT_SOURCE_DIR}/golden/constants.h --header ${KPA_REGMAP_HEADER}
          --sv-package ${KPA_REGMAP_SV}
  DEPENDS ${KPA_REGMAP_TABLE} ${KPA_REGMAP_TOOL} ${PROJECT_SOURCE_DIR}/golden/constants.h
  COMMENT "Register map: kpa_regmap.h and kpa_regmap_pkg.sv from rtl/kpa_regmap.json")
add_custom_target(kpa_regmap DEPENDS ${KPA_REGMAP_HEADER} ${KPA_REGMAP_SV})

# The model-free part of the driver: the register-level driver over a Bus, its records, the
# mapped bus and its C-sim register model, the csim and mmio backends. kpa_io and the tests'
# helpers (kpa_testutil) link this alone, so that they hold no Verilator model.
add_library(kpa_driver_core csim_backend.cc device.cc mapped_bus.cc register_model.cc
                            mmio_backend.cc records.cc ${KPA_REGMAP_HEADER})
add_dependencies(kpa_driver_core kpa_regmap)
target_link_libraries(kpa_driver_core PRIVATE kpa_hls $<BUILD_INTERFACE:kpa_warnings>
                      PUBLIC kpa_golden kpa_root)

# The rtl backend (rtl_bus.cc, rtl_backend.cc) runs Device over a Verilator model of the RTL top
# kpa_accel (rtl/accel.cmake), and the registry (backend.cc) names it: kpa_driver over the
# design's model (kpa_rtl_accel, 8 levels), and kpa_driver_l4 over the build of 4 levels
# (kpa_rtl_accel_l4) for the test of such builds (testbench/driver/rtl_levels_test.cc). The two
# models are one class: a binary links one of these libraries, not both.
function(kpa_driver_library name model)
  add_library(${name} backend.cc rtl_bus.cc rtl_backend.cc ${KPA_REGMAP_HEADER})
  add_dependencies(${name} kpa_regmap)
  target_link_libraries(${name} PRIVATE kpa_hls ${model} $<BUILD_INTERFACE:kpa_warnings>
                        PUBLIC kpa_driver_core)
endfunction()
kpa_driver_library(kpa_driver kpa_rtl_accel)
kpa_driver_library(kpa_driver_l4 kpa_rtl_accel_l4)
