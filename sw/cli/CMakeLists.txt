# The kpaccel executable (build/kpaccel): main.cc's command table, one cmd_<name>.cc a command,
# the shared argument parser (args.h).
add_executable(kpaccel main.cc args.cc cmd_detect.cc cmd_demo.cc)
target_link_libraries(kpaccel PRIVATE kpa_io kpa_driver kpa_root kpa_warnings)
set_target_properties(kpaccel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
