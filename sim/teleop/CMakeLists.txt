# The teleoperation channel and link, the motion mapping and the virtual operator: Eigen and
# hapnav_haptics only.
hapnav_add_sim_package(teleop PUBLIC hapnav_haptics)
