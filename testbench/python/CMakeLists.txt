# Tests of the Python module kpaccel (python/), registered when the module is built: each class
# of kpaccel_test.py is a CTest test (label python), run by the interpreter the module was built
# for with PYTHONPATH the module's build folder. The built kpaccel is the reference of depth,
# localize and the error lines; ReadmeExample runs the Python example of README.md.
if(NOT TARGET kpaccel_python)
  return()
endif()
foreach(class Detect Match Depth Localize ReadmeExample Install)
  string(TOLOWER ${class} name)
  add_test(NAME python_${name}
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=$<TARGET_FILE_DIR:kpaccel_python>
            KPACCEL=$<TARGET_FILE:kpaccel> KPA_SAMPLE_DATA=${KPA_SAMPLE_DATA}
            KPA_README=${PROJECT_SOURCE_DIR}/README.md KPA_BUILD_DIR=${PROJECT_BINARY_DIR}
            CMAKE_COMMAND=${CMAKE_COMMAND}
            ${KPA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kpaccel_test.py ${class})
  set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 120)
endforeach()
