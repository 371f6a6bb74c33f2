# The closed loop (virtual operator → master → channel → slave → forces) and the operator study.
hapnav_add_sim_package(study
  PUBLIC hapnav_sim_scenario hapnav_sim_teleop hapnav_sim_robot hapnav_sim_common hapnav_haptics)
