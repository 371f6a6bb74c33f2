include(GoogleTest)

# The headers nearly every test includes, parsed once: the first test executable precompiles
# them and every other one reuses that header (same compiler flags on every test target).
set(HAPNAV_TEST_PCH_OWNER "")
function(hapnav_use_test_pch target)
  if(HAPNAV_TEST_PCH_OWNER)
    target_precompile_headers(${target} REUSE_FROM ${HAPNAV_TEST_PCH_OWNER})
  else()
    target_precompile_headers(${target} PRIVATE
      <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <yaml-cpp/yaml.h>
      <algorithm> <array> <cmath> <filesystem> <fstream> <limits> <memory> <random> <string> <vector>)
    set(HAPNAV_TEST_PCH_OWNER ${target} PARENT_SCOPE)
  endif()
endfunction()

# One test executable per folder; every TEST becomes its own ctest test, labelled with the
# folder. ASAN_SKIP takes a gtest filter of the folder's tests that the asan preset leaves out
# (labelled asan_skip instead; see "What the asan stage runs" in docs/testing.md).
function(hapnav_add_test_folder name folder library)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "ASAN_SKIP" "")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  # Allocation-counting tests replace the global operator new: they get executables of their own.
  list(FILTER sources EXCLUDE REGEX "_alloc_test\\.cc$")
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${library} hapnav_test_support GTest::gtest GTest::gtest_main
                        hapnav_warnings hapnav_glue_code)
  hapnav_use_test_pch(${name})
  set(HAPNAV_TEST_PCH_OWNER ${HAPNAV_TEST_PCH_OWNER} PARENT_SCOPE)
  if(arg_ASAN_SKIP)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${arg_ASAN_SKIP}"
                         PROPERTIES LABELS ${folder})
    # One label only: gtest_discover_tests flattens a list given as a property value.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_ASAN_SKIP}"
                         PROPERTIES LABELS asan_skip)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
  endif()
endfunction()

add_library(hapnav_test_support INTERFACE)
target_include_directories(hapnav_test_support INTERFACE ${PROJECT_SOURCE_DIR})
# Real files written elsewhere (../shared/data/real); tests using them skip when it is absent.
target_compile_definitions(hapnav_test_support INTERFACE
  HAPNAV_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/real"
  HAPNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

hapnav_add_test_folder(hapnav_haptics_tests haptics hapnav_haptics)
hapnav_add_test_folder(hapnav_perception_tests perception hapnav_perception)
# One test executable per sim package, linking that package only (tests/sim/<package>).
foreach(package common io robot teleop curve scenario study device live)
  hapnav_add_test_folder(hapnav_sim_${package}_tests sim/${package} hapnav_sim_${package})
endforeach()
# The agreement test with ITK's Maurer distance map calls ITK itself.
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKDistanceMap)
target_include_directories(hapnav_sim_io_tests SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_link_libraries(hapnav_sim_io_tests PRIVATE ${ITK_LIBRARIES})
# The NIfTI-2 tests write their files through nifticlib (its directory ahead of ITK's, as in sim/io).
target_include_directories(hapnav_sim_io_tests SYSTEM BEFORE PRIVATE ${HAPNAV_NIFTI2_INCLUDE_DIR})
# The image-header tests write their PNG and TIFF files through OpenCV.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
target_include_directories(hapnav_sim_io_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(hapnav_sim_io_tests PRIVATE ${OpenCV_LIBS})
# Under asan, the stability suite leaves out the 0.1 mm plane and oblique wall (each field ~0.75 GB
# while it is built; the compact regions cover 0.1 mm there).
hapnav_add_test_folder(hapnav_stability_tests stability hapnav_sim
  ASAN_SKIP "DirectionStability.MaxNormalIsSteadyOnVoxelPlanesAndObliqueWallsAtATenthOfAMillimetre")
# The live window's script format, display state and 3D camera (no window opens).
hapnav_add_test_folder(hapnav_apps_live_tests apps/live hapnav_live_window)
# Under asan, the integration suite leaves out the study's outcome statistics (the study runner
# runs under asan in tests/sim and cli.study), the texture-and-lighting sweep of the labelling
# (each view's IoU and click tests stay) and the run-twice determinism check.
hapnav_add_test_folder(hapnav_integration_tests integration hapnav_sim
  ASAN_SKIP "StudyOutcomeTest.*:*LabellingIsStableUnderTextureNoiseAndLighting*:ScenarioClicks.SameScenarioSameClicksAndForces")

# Allocation-counting tests: each links the counter that replaces the global allocator, so each
# is an executable of its own; it links the library of its folder (tests/sim/<package> links
# hapnav_sim_<package>).
file(GLOB_RECURSE alloc_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_alloc_test.cc)
foreach(src ${alloc_tests})
  get_filename_component(stem ${src} NAME_WE)
  get_filename_component(folder_path ${src} DIRECTORY)
  file(RELATIVE_PATH folder ${CMAKE_CURRENT_SOURCE_DIR} ${folder_path})
  if(folder STREQUAL "haptics")
    set(library hapnav_haptics)
  elseif(folder STREQUAL "perception")
    set(library hapnav_perception)
  elseif(folder MATCHES "^sim/([a-z]+)$")
    set(library hapnav_sim_${CMAKE_MATCH_1})
  else()
    set(library hapnav_sim)
  endif()
  add_executable(${stem} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cc)
  target_link_libraries(${stem} PRIVATE ${library} hapnav_test_support GTest::gtest GTest::gtest_main
                        hapnav_warnings hapnav_glue_code)
  hapnav_use_test_pch(${stem})
  gtest_discover_tests(${stem} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS alloc)
endforeach()

# Command-line tests drive the built `hapnav` executable.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
# The house style: every C++ file as .clang-format lays it out (clang-format from scripts/setup.sh).
find_program(HAPNAV_CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
set(style_sources "")
foreach(folder haptics perception sim apps bench tests examples)
  file(GLOB_RECURSE found CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.h ${PROJECT_SOURCE_DIR}/${folder}/*.cc)
  list(APPEND style_sources ${found})
endforeach()
add_test(NAME style.clang_format COMMAND ${HAPNAV_CLANG_FORMAT} --dry-run -Werror ${style_sources})
set_tests_properties(style.clang_format PROPERTIES LABELS style)

# The installed package and a program built against it.
add_subdirectory(install)
# Hostile inputs through every command (issue 13); they also drive `hapnav`.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reliability/CMakeLists.txt)
  add_subdirectory(reliability)
endif()

# ITK's own neighbourhood-iterator templates, instantiated in this test by the Maurer filter,
# offset a null pointer (itkConstNeighborhoodIterator.hxx); that UBSan check is off for this one
# file, which runs no hapnav code that the check would otherwise cover.
if(HAPNAV_SANITIZE)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sim/io/itk_distance_agreement_test.cc
    PROPERTIES COMPILE_OPTIONS "-fno-sanitize=pointer-overflow" SKIP_PRECOMPILE_HEADERS ON)
endif()

# The longest tests start first. With --parallel, ctest starts tests in descending COST, which a
# fresh clone (no Testing/Temporary/CTestCostData.txt yet) does not know; a long test started
# last is the tail of the whole run. Seconds on the 2-core machine, release build.
set(HAPNAV_LONG_TESTS
  StudyOutcomeTest.HapticSupportCutsErrorsSignificantly 60
  DirectionStability.MaxNormalIsSteadyOnVoxelPlanesAndObliqueWallsAtATenthOfAMillimetre 43
  DirectionStability.MaxNormalOnTheVoxelGapAndCornerIsNoLessSteadyThanTheMedialPlanesAllow 18)
# Discovered gtest names exist only once ctest has read the discovery scripts; this script,
# appended after them, sets their cost (set_tests_properties of a name ctest does not define is
# ignored there).
set(costs_script "")
set(pairs ${HAPNAV_LONG_TESTS})
while(pairs)
  list(POP_FRONT pairs test cost)
  string(APPEND costs_script "set_tests_properties([==[${test}]==] PROPERTIES COST ${cost})\n")
endwhile()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/hapnav_test_costs.cmake "${costs_script}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/hapnav_test_costs.cmake)
