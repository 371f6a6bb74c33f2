# `hapnav curve`: force against distance on the analytic and voxel regions, and its report.
hapnav_add_sim_package(curve PUBLIC hapnav_sim_common hapnav_haptics)
