# The test install_consumer: the installed kpaccel package works for a project outside the
# build. Steps, each named when it fails:
#   1 install      cmake --install <build> --prefix <fresh temporary prefix>
#   2 prefix       what is there: the package files, bin/kpaccel (which runs --help), every
#                  quoted #include of an installed header found under include/kpaccel, nothing
#                  from testbench/, no installed CMake file naming the source or build tree
#   3 configure    testbench/install/consumer against the prefix (CMAKE_PREFIX_PATH), in a
#                  fresh build folder, same generator, configuration and C++ compiler
#   4 build        the consumer
#   5 run          the consumer (its own checks: depth error, localization)
# The temporary folder (under $TMPDIR, else /tmp) is removed whatever the outcome.
#
# Usage (what testbench/install/CMakeLists.txt registers):
#   cmake -DBUILD_DIR=<build> -DSOURCE_DIR=<source root> -DCONSUMER_DIR=<consumer source>
#         -DGENERATOR=<generator> -DCONFIG=<configuration> -DCXX_COMPILER=<compiler>
#         [-DMAKE_PROGRAM=<make program>] [-DCXX_LAUNCHER=<launcher>]
#         -DINCLUDEDIR=<dir> -DLIBDIR=<dir> -DBINDIR=<dir> -P install_test.cmake
# (INCLUDEDIR, LIBDIR, BINDIR: the CMAKE_INSTALL_*DIR of the build, relative to the prefix.)

foreach(var BUILD_DIR SOURCE_DIR CONSUMER_DIR GENERATOR CONFIG CXX_COMPILER INCLUDEDIR LIBDIR
            BINDIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_test.cmake: -D${var}=... is needed")
  endif()
endforeach()

if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(tmp_root "$ENV{TMPDIR}")
else()
  set(tmp_root /tmp)
endif()
string(RANDOM LENGTH 12 ALPHABET abcdefghijklmnopqrstuvwxyz0123456789 suffix)
set(work "${tmp_root}/kpaccel-install-test-${suffix}")
if(EXISTS "${work}")
  message(FATAL_ERROR "install_consumer: ${work} exists already")
endif()
set(prefix "${work}/prefix")
set(consumer_build "${work}/consumer-build")
file(MAKE_DIRECTORY "${prefix}" "${consumer_build}")

# Removes the temporary folder and stops, naming the step and what went wrong.
function(fail step what)
  file(REMOVE_RECURSE "${work}")
  message(FATAL_ERROR "install_consumer: step '${step}' failed: ${what}")
endfunction()

# Runs the command after the step's name; on a non-zero exit prints its output and fails.
# Sets <step>_output in the caller to what it printed.
function(run step)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${work}" RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE out)
  set(${step}_output "${out}" PARENT_SCOPE)
  if(NOT rc STREQUAL "0")
    list(JOIN ARGN " " cmd)
    message("${out}")
    set(hint "")
    if(step STREQUAL "install")
      set(hint " (the test expects a complete build: cmake --build first)")
    endif()
    fail(${step} "`${cmd}` exited with ${rc}${hint}")
  endif()
endfunction()

string(TIMESTAMP t0 "%s")

# 1: install.
run(install ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}" --config "${CONFIG}")
string(REGEX MATCHALL "-- (Installing|Up-to-date): " copied "${install_output}")
list(LENGTH copied n_copied)
message("1 install: ${n_copied} files into ${prefix}")

# 2: the prefix.
set(pkg "${prefix}/${LIBDIR}/cmake/kpaccel")
foreach(f "${pkg}/kpaccelConfig.cmake" "${pkg}/kpaccelConfigVersion.cmake"
          "${pkg}/kpaccelTargets.cmake" "${prefix}/${BINDIR}/kpaccel"
          "${prefix}/${INCLUDEDIR}/kpaccel/sw/depth/depth.h")
  if(NOT EXISTS "${f}")
    fail(prefix "${f} is not installed")
  endif()
endforeach()
run(prefix "${prefix}/${BINDIR}/kpaccel" --help)
file(GLOB_RECURSE installed RELATIVE "${prefix}" "${prefix}/*")
foreach(f IN LISTS installed)
  if(f MATCHES "testbench")
    fail(prefix "${f} is installed (nothing of testbench/ is)")
  endif()
endforeach()
set(inc "${prefix}/${INCLUDEDIR}/kpaccel")
file(GLOB_RECURSE headers "${inc}/*.h")
list(LENGTH headers n_headers)
if(n_headers EQUAL 0)
  fail(prefix "no header under ${inc}")
endif()
foreach(h IN LISTS headers)
  file(STRINGS "${h}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*$" "\\1" name "${line}")
    if(NOT EXISTS "${inc}/${name}")
      file(RELATIVE_PATH rel "${inc}" "${h}")
      fail(prefix "${rel} includes \"${name}\", which is not installed")
    endif()
  endforeach()
endforeach()
file(GLOB cmake_files "${pkg}/*.cmake")
foreach(f IN LISTS cmake_files)
  file(READ "${f}" text)
  foreach(tree "${SOURCE_DIR}" "${BUILD_DIR}")
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      fail(prefix "${f} names ${tree}: the package must not depend on the tree it came from")
    endif()
  endforeach()
endforeach()
message("2 prefix: ${n_headers} headers, their includes all installed; bin/kpaccel runs")

# 3: configure the consumer.
set(configure_args -S "${CONSUMER_DIR}" -B "${consumer_build}" -G "${GENERATOR}"
    "-DCMAKE_BUILD_TYPE=${CONFIG}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(MAKE_PROGRAM)
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CXX_LAUNCHER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER}")
endif()
run(configure ${CMAKE_COMMAND} ${configure_args})
file(STRINGS "${consumer_build}/CMakeCache.txt" found_dir REGEX "^kpaccel_DIR:")
string(REGEX REPLACE "^[^=]*=" "" found_dir "${found_dir}")
file(REAL_PATH "${found_dir}" found_dir)
file(REAL_PATH "${pkg}" pkg_real)
if(NOT found_dir STREQUAL pkg_real)
  fail(configure "find_package(kpaccel) took ${found_dir}, not the fresh install ${pkg_real}")
endif()
message("3 configure: find_package(kpaccel) found ${found_dir}")

# 4: build it.
run(build ${CMAKE_COMMAND} --build "${consumer_build}" --config "${CONFIG}")
message("4 build: kpaccel_consumer built")

# 5: run it.
set(exe "${consumer_build}/${CONFIG}/kpaccel_consumer")
if(NOT EXISTS "${exe}")
  set(exe "${consumer_build}/kpaccel_consumer")
endif()
if(NOT EXISTS "${exe}")
  fail(run "no kpaccel_consumer in ${consumer_build}")
endif()
run(run "${exe}")
message("${run_output}")

file(REMOVE_RECURSE "${work}")
string(TIMESTAMP t1 "%s")
math(EXPR seconds "${t1} - ${t0}")
message("install_consumer: passed in ${seconds} s")
