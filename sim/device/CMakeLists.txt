# The network device bridge (docs/device.md "The network device bridge"): the UDP message contract
# with CRTK names, its strict parser, the force watchdog and NetworkMasterDevice, a
# haptics::HapticDevice over a POSIX UDP socket. hapnav_haptics and the C library only.
hapnav_add_sim_package(device PUBLIC hapnav_haptics)
