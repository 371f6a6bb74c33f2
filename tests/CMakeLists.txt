include(GoogleTest)

# One test executable per folder; every TEST becomes its own ctest test. The folder's tests link
# `library` (the module under test and what it depends on).
function(hapnav_add_test_folder name folder library)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  # Allocation-counting tests replace the global operator new: they get executables of their own.
  list(FILTER sources EXCLUDE REGEX "_alloc_test\\.cc$")
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} hapnav_test_support GTest::gtest GTest::gtest_main hapnav_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endfunction()

add_library(hapnav_test_support INTERFACE)
target_include_directories(hapnav_test_support INTERFACE ${PROJECT_SOURCE_DIR})
# Real files written elsewhere (../shared/data/real); tests using them skip when it is absent.
target_compile_definitions(hapnav_test_support INTERFACE
  HAPNAV_REAL_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/real"
  HAPNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

hapnav_add_test_folder(hapnav_haptics_tests haptics hapnav_haptics)
hapnav_add_test_folder(hapnav_perception_tests perception hapnav_perception)
hapnav_add_test_folder(hapnav_sim_tests sim hapnav_sim)
hapnav_add_test_folder(hapnav_stability_tests stability hapnav_sim)
hapnav_add_test_folder(hapnav_integration_tests integration hapnav_sim)

# Allocation-counting tests: each links the counter that replaces the global allocator, so each
# is an executable of its own; it links the library of its folder.
file(GLOB alloc_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_alloc_test.cc)
foreach(src ${alloc_tests})
  get_filename_component(stem ${src} NAME_WE)
  get_filename_component(folder_path ${src} DIRECTORY)
  get_filename_component(folder ${folder_path} NAME)
  if(folder STREQUAL "haptics")
    set(library hapnav_haptics)
  elseif(folder STREQUAL "perception")
    set(library hapnav_perception)
  else()
    set(library hapnav_sim)
  endif()
  add_executable(${stem} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cc)
  target_link_libraries(${stem} PRIVATE ${library} hapnav_test_support GTest::gtest GTest::gtest_main hapnav_warnings)
  gtest_discover_tests(${stem} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS alloc)
endforeach()

# Command-line tests drive the built `hapnav` executable.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
# Hostile inputs through every command (issue 13); they also drive `hapnav`.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reliability/CMakeLists.txt)
  add_subdirectory(reliability)
endif()

# ITK's own neighbourhood-iterator templates, instantiated in this test by the Maurer filter,
# offset a null pointer (itkConstNeighborhoodIterator.hxx); that UBSan check is off for this one
# file, which runs no hapnav code that the check would otherwise cover.
if(HAPNAV_SANITIZE)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sim/itk_distance_agreement_test.cc
    PROPERTIES COMPILE_OPTIONS "-fno-sanitize=pointer-overflow")
endif()
