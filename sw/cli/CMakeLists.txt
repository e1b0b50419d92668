# The kpaccel executable (build/kpaccel): main.cc's command table, one cmd_<name>.cc a command
# (picked up here by name), the shared argument parser (args.h) and detection options
# (detect_options.h). It links every host component, so a new command needs only its file and
# its line in main.cc and commands.h.
#
# The program is compiled once (the object library kpa_cli) and linked over kpa_driver, whose rtl
# backend is the design's model of 8 levels; testbench/cli links the same objects over
# kpa_driver_l4 (kpaccel_l4) to run the commands against a device of fewer levels.
file(GLOB kpa_cli_commands CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
add_library(kpa_cli OBJECT main.cc args.cc detect_options.cc ${kpa_cli_commands})
foreach(component io scene match geometry calib depth map)
  target_link_libraries(kpa_cli PUBLIC kpa_${component})
endforeach()
target_link_libraries(kpa_cli PUBLIC kpa_driver_core kpa_root PRIVATE kpa_warnings)
add_executable(kpaccel)
target_link_libraries(kpaccel PRIVATE kpa_cli kpa_driver)
set_target_properties(kpaccel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
