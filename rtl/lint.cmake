# `verilator --lint-only -Wall` on every module of the RTL (each as its own top, with the
# sources it instantiates) and on the full front end. Run by the CTest test rtl_lint.
# Inputs: VERILATOR (the binary), SOURCES (the .sv files, leaves first, top last).
set(failed "")
foreach(src ${SOURCES})
  if(NOT src MATCHES "\\.sv$")
    continue()
  endif()
  get_filename_component(top ${src} NAME_WE)
  execute_process(COMMAND ${VERILATOR} --lint-only -Wall --top-module ${top} ${SOURCES}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message("${out}")
    list(APPEND failed ${top})
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "lint failed: ${failed}")
endif()
message("lint clean: ${SOURCES}")
