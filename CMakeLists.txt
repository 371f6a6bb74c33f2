cmake_minimum_required(VERSION 3.25)
# C is enabled because ITK's HDF5 module (used by the sim loaders) try-compiles a C file.
project(hapnav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HAPNAV_BUILD_TESTS "Build the test suite" ON)
option(HAPNAV_BUILD_BENCH "Build the benchmarks" ON)
option(HAPNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HAPNAV_CCACHE "Compile through ccache when it is installed" ON)

# ccache (scripts/setup.sh installs it): repeated builds of the same sources on one machine come
# from its cache. A launcher given on the command line is kept.
if(HAPNAV_CCACHE)
  find_program(HAPNAV_CCACHE_PROGRAM ccache)
  if(HAPNAV_CCACHE_PROGRAM)
    foreach(lang C CXX)
      if(NOT CMAKE_${lang}_COMPILER_LAUNCHER)
        set(CMAKE_${lang}_COMPILER_LAUNCHER ${HAPNAV_CCACHE_PROGRAM})
      endif()
    endforeach()
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings are errors on hapnav's own code only (an interface target linked privately).
add_library(hapnav_warnings INTERFACE)
target_compile_options(hapnav_warnings INTERFACE -Wall -Wextra -Werror)

if(HAPNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(haptics)
add_subdirectory(perception)
add_subdirectory(sim)
add_subdirectory(apps)

if(HAPNAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(HAPNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
