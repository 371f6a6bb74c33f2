# hapnav's sim packages (docs/architecture.md, "The sim packages"): one folder and one static
# library each, linking only what it uses. hapnav_sim is all of them, for the command line.
#
#   common    files, errors, names and budgets; the standard library and fmt only
#   io        YAML, meshes (assimp), volumes (ITK, nifticlib), label tables
#   robot     URDF (urdfdom), the Bullet arm, inverse kinematics, the slave world
#   teleop    the channel, the master–slave link and the virtual operator; haptics only
#   curve     force against distance on the analytic and voxel regions
#   scenario  a scenario file, its world, view, clicks, run and reports
#   study     the closed loop and the operator study
#   device    the network device bridge: UDP messages with CRTK names, the watchdog, the network master
#   live      the real-time 1 kHz loop with a device in it (`hapnav serve`) and its recording

# hapnav_add_sim_package(<name> [PUBLIC targets…] [PRIVATE targets…]): the library
# hapnav_sim_<name> from the *.cc files of the folder that calls it (sim/<name>).
function(hapnav_add_sim_package name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "PUBLIC;PRIVATE")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  add_library(hapnav_sim_${name} STATIC ${sources})
  hapnav_include_from_root(hapnav_sim_${name})
  target_link_libraries(hapnav_sim_${name} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE} $<BUILD_INTERFACE:hapnav_warnings>)
endfunction()

add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(robot)
add_subdirectory(teleop)
add_subdirectory(curve)
add_subdirectory(scenario)
add_subdirectory(study)
add_subdirectory(device)
add_subdirectory(live)

add_library(hapnav_sim INTERFACE)
target_link_libraries(hapnav_sim INTERFACE
  hapnav_sim_common hapnav_sim_io hapnav_sim_robot hapnav_sim_teleop hapnav_sim_curve
  hapnav_sim_scenario hapnav_sim_study hapnav_sim_device hapnav_sim_live)
