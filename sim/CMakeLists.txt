# hapnav_sim: runners, files and (with the slave-robot work) the physics engine.
file(GLOB HAPNAV_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hapnav_sim STATIC ${HAPNAV_SIM_SOURCES})
target_include_directories(hapnav_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hapnav_sim PUBLIC hapnav_haptics fmt::fmt PRIVATE hapnav_warnings)
