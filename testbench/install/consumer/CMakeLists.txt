# A project outside the kpaccel build that uses the installed package: what the test
# install_consumer (testbench/install/CMakeLists.txt) configures against a fresh install, with
# -DCMAKE_PREFIX_PATH=<prefix>. It builds one program, kpaccel_consumer (main.cc).
cmake_minimum_required(VERSION 3.25)
project(kpaccel_consumer LANGUAGES CXX)

find_package(kpaccel 0.1 REQUIRED)
message(STATUS "kpaccel ${kpaccel_VERSION} from ${kpaccel_DIR}")

add_executable(kpaccel_consumer main.cc)
# The C++ standard comes from the package (kpaccel::root requires C++17).
target_link_libraries(kpaccel_consumer PRIVATE kpaccel::depth kpaccel::map kpaccel::scene
                      kpaccel::driver)
target_compile_options(kpaccel_consumer PRIVATE -Wall -Wextra -Werror)
