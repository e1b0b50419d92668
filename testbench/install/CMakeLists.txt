# The installed package (docs/install.md): the test install_consumer (install_test.cmake)
# installs the build into a fresh temporary prefix, checks what is there, and configures, builds
# and runs consumer/ (a project of its own that finds the package with find_package(kpaccel))
# against it with this build's generator, configuration and C++ compiler. It runs on a built
# tree, as every test does (`make test` builds first), and takes some seconds.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer "-DGENERATOR=${CMAKE_GENERATOR}"
          -DCONFIG=$<CONFIG> -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM} -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
          -DBINDIR=${CMAKE_INSTALL_BINDIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 300)
