# The `hapnav` command line.
find_program(HAPNAV_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT HAPNAV_PYTHON)
  find_program(HAPNAV_PYTHON NAMES python3 REQUIRED)
endif()

# The live window (`hapnav live`): its own folder and libraries.
add_subdirectory(live)

file(GLOB HAPNAV_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(hapnav ${HAPNAV_APP_SOURCES})
target_link_libraries(hapnav PRIVATE hapnav_sim hapnav_live_window CLI11::CLI11 fmt::fmt hapnav_warnings hapnav_glue_code)
# CLI11 is header-only and every command includes it: parsed once, in the precompiled header.
target_precompile_headers(hapnav PRIVATE <CLI/CLI.hpp> <fmt/format.h> <iostream> <string> <vector>)
target_compile_definitions(hapnav PRIVATE
  HAPNAV_PYTHON="${HAPNAV_PYTHON}"
  HAPNAV_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_forces.py"
  HAPNAV_STUDY_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_study.py"
  HAPNAV_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  HAPNAV_VERSION="${PROJECT_VERSION}")
