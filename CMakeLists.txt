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
# from its cache. A launcher given on the command line is kept. The tests and the command line
# compile with precompiled headers, which ccache caches only with the sloppiness set here.
if(HAPNAV_CCACHE)
  find_program(HAPNAV_CCACHE_PROGRAM ccache)
  find_program(HAPNAV_ENV_PROGRAM env)
  if(HAPNAV_CCACHE_PROGRAM AND HAPNAV_ENV_PROGRAM)
    foreach(lang C CXX)
      if(NOT CMAKE_${lang}_COMPILER_LAUNCHER)
        set(CMAKE_${lang}_COMPILER_LAUNCHER
            ${HAPNAV_ENV_PROGRAM} CCACHE_SLOPPINESS=pch_defines,time_macros ${HAPNAV_CCACHE_PROGRAM})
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

# Glue code (the tests' own code and the command line's option handling) compiles at -O1 in the
# optimised builds: it runs a negligible share of any test or run, while the libraries it calls
# keep the build type's flags. -O1 cuts these files' compile time by about a sixth. At -O1 GCC 12
# reports -Warray-bounds and -Wstringop-overflow on std::string copies it inlines from libstdc++ into a std::filesystem::path
# (a known false positive, GCC bug 105651): off for this code only.
add_library(hapnav_glue_code INTERFACE)
target_compile_options(hapnav_glue_code INTERFACE $<$<CONFIG:Release,RelWithDebInfo>:-O1 -Wno-array-bounds -Wno-stringop-overflow>)

if(HAPNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # The libraries carry both sanitizers; glue code (tests and the command line) carries ASan only.
  # UBSan's checks double a test file's compile time (30 s against 18 s under ASan alone) and
  # would check the harness rather than hapnav: every library function a test calls is checked
  # where it is compiled.
  target_compile_options(hapnav_glue_code INTERFACE -fno-sanitize=undefined)
endif()

# A library's headers are included from the repository root ("haptics/force_model.h") in the
# tree, and from PREFIX/include/hapnav once installed.
function(hapnav_include_from_root target)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hapnav>)
endfunction()
include(GNUInstallDirs)

add_subdirectory(haptics)
add_subdirectory(perception)
add_subdirectory(sim)
add_subdirectory(apps)

# `cmake --install`: the libraries, their headers under include/hapnav/, the package
# (find_package(hapnav): hapnav::haptics, hapnav::perception, hapnav::sim and hapnav::sim_<package>),
# the command line and its plot scripts (share/hapnav/scripts, where an installed `hapnav` looks).
set(HAPNAV_LIBRARIES hapnav_haptics hapnav_perception hapnav_sim)
foreach(package common io robot teleop curve scenario study device live)
  list(APPEND HAPNAV_LIBRARIES hapnav_sim_${package})
endforeach()
foreach(target ${HAPNAV_LIBRARIES})
  string(REPLACE "hapnav_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  add_library(hapnav::${export_name} ALIAS ${target})
endforeach()
install(TARGETS ${HAPNAV_LIBRARIES} EXPORT hapnavTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY haptics perception sim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hapnav
        FILES_MATCHING PATTERN "*.h")
install(EXPORT hapnavTargets NAMESPACE hapnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hapnav)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/hapnavConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/hapnavConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hapnav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hapnavConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hapnavConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hapnavConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hapnav)
install(TARGETS hapnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES scripts/plot_forces.py scripts/plot_study.py DESTINATION ${CMAKE_INSTALL_DATADIR}/hapnav/scripts)

if(HAPNAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(HAPNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
