# The live run: the scenario's slave and force models on a 1 kHz real-time thread with a device in
# the loop (the network bridge of sim/device) through the study's teleoperation link, and its
# recording in the run format. Behind `hapnav serve`.
hapnav_add_sim_package(live
  PUBLIC hapnav_sim_device hapnav_sim_scenario hapnav_sim_teleop hapnav_sim_common hapnav_haptics)
