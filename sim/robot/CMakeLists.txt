# The slave arm: its URDF (urdfdom), its Bullet multibody, inverse kinematics and joint gains,
# and the slave world with the tissue meshes.
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)

hapnav_add_sim_package(robot
  PUBLIC hapnav_sim_common hapnav_sim_io hapnav_haptics ${BULLET_LIBRARIES}
  PRIVATE urdfdom::urdfdom_model)
# Bullet's types appear in bullet_robot.h and slave_world.h.
target_include_directories(hapnav_sim_robot SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
