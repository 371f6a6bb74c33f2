# The live window behind `hapnav live` (docs/live.md). hapnav_live_script: its script format and
# what it shows of a run (no OpenGL, unit-tested); hapnav_live_window: the GLFW window with Dear
# ImGui (Debian's libimgui.a holds its GLFW and OpenGL 3 backends), the view's clicks, the mouse
# master and the workstation.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HAPNAV_GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(HAPNAV_IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(HAPNAV_FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
# The backends' headers sit in a folder of their own beside imgui.h.
find_path(HAPNAV_IMGUI_BACKENDS imgui_impl_glfw.h HINTS ${HAPNAV_IMGUI_INCLUDE_DIRS} PATH_SUFFIXES backends REQUIRED)

add_library(hapnav_live_script STATIC live_script.cc live_display.cc)
hapnav_include_from_root(hapnav_live_script)
target_link_libraries(hapnav_live_script PUBLIC hapnav_sim_io hapnav_sim_live PRIVATE hapnav_warnings)

add_library(hapnav_live_window STATIC live_window.cc live_workstation.cc mouse_master.cc scene_view.cc view_clicks.cc)
hapnav_include_from_root(hapnav_live_window)
# ImGui's and GLFW's headers are theirs: no warnings from them.
target_include_directories(hapnav_live_window SYSTEM PRIVATE ${HAPNAV_IMGUI_INCLUDE_DIRS} ${HAPNAV_IMGUI_BACKENDS})
target_link_libraries(hapnav_live_window
  PUBLIC hapnav_live_script hapnav_sim_live hapnav_sim_scenario hapnav_sim_device hapnav_sim_robot hapnav_perception
  PRIVATE PkgConfig::HAPNAV_IMGUI PkgConfig::HAPNAV_GLFW PkgConfig::HAPNAV_FREETYPE OpenGL::OpenGL ${CMAKE_DL_LIBS}
          hapnav_warnings)
