# A scenario file: its rules, its files, the world, the camera view and clicks, the scripted run
# and its reports.
hapnav_add_sim_package(scenario
  PUBLIC hapnav_sim_common hapnav_sim_io hapnav_sim_robot hapnav_haptics hapnav_perception)
