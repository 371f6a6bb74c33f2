# Input files and their errors, names, memory budgets, number formats and staged outputs.
hapnav_add_sim_package(common PUBLIC fmt::fmt)
