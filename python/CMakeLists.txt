# The Python module kpaccel (kpaccel.cc, pybind11): detect, match, depth and localize of the
# host library on numpy arrays. It is built into <build>/python/ (import it with
# PYTHONPATH=<build>/python) and installed into <prefix>/${KPA_PYTHON_INSTALL_DIR}, install
# component `python` (docs/install.md). It needs pybind11 (Debian's pybind11-dev) and the
# Python 3 headers (python3-dev); without them this folder adds nothing. At run time the
# module imports numpy and cv2 (python3-numpy, python3-opencv).

# The interpreter the module is for: Python_EXECUTABLE when given on the command line, else the
# first python3 that imports numpy and cv2, of the one on the PATH and /usr/bin/python3. Debian
# installs python3-numpy and python3-opencv for its system interpreter, which a python3 of pyenv
# or of a virtualenv ahead of it on the PATH does not see. It is found as `Python` (FindPython,
# version 3), apart from the Python3 that runs the build's scripts (sw/driver), which it leaves
# as it is.
if(NOT Python_EXECUTABLE)
  find_program(kpa_path_python3 NAMES python3 NO_CACHE)
  foreach(candidate IN ITEMS ${kpa_path_python3} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import numpy, cv2" RESULT_VARIABLE rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(Python_EXECUTABLE ${candidate})
      break()
    endif()
  endforeach()
  if(NOT Python_EXECUTABLE)
    message(STATUS "python: no python3 imports numpy and cv2 (python3-numpy, python3-opencv); "
                   "the module's tests fail until they are installed")
  endif()
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_Development.Module_FOUND OR NOT pybind11_FOUND)
  message(STATUS "python: the module kpaccel is not built: it needs pybind11-dev and "
                 "python3-dev (scripts/setup.sh installs them)")
  return()
endif()
message(STATUS "python: the module kpaccel for ${Python_EXECUTABLE} (${Python_VERSION})")

# The target is kpaccel_python (kpaccel is the executable); the file is kpaccel<EXT_SUFFIX>.
# No link-time optimization (pybind11_add_module's default): the module is one thin file over
# the static libraries, which are compiled without it.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(kpaccel_python MODULE kpaccel.cc)
set_target_properties(kpaccel_python PROPERTIES OUTPUT_NAME kpaccel
                                                LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(kpaccel_python PRIVATE kpa_driver kpa_depth kpa_map kpa_warnings)

# Installed into the interpreter's site-packages folder taken relative to its prefix
# (sys.prefix): lib/python3/dist-packages for Debian's /usr/bin/python3, so that
# `--prefix /usr` puts it where that python3 finds it; for another prefix, PYTHONPATH names it.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sys; print(sys.prefix)"
                OUTPUT_VARIABLE python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
set(site lib/python3/dist-packages)
if(IS_ABSOLUTE "${python_prefix}" AND IS_ABSOLUTE "${Python_SITEARCH}")
  file(RELATIVE_PATH under_prefix "${python_prefix}" "${Python_SITEARCH}")
  if(NOT under_prefix MATCHES "^\\.\\.")
    set(site ${under_prefix})
  endif()
endif()
set(KPA_PYTHON_INSTALL_DIR ${site} CACHE STRING
    "Folder of the Python module kpaccel under the install prefix")
install(TARGETS kpaccel_python LIBRARY DESTINATION ${KPA_PYTHON_INSTALL_DIR} COMPONENT python)

# For testbench/python: the interpreter the tests run the module with.
set(KPA_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)
