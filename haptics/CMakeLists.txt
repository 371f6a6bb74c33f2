# hapnav_haptics: the numerical core. Eigen and the standard library only (DESIGN §2).
file(GLOB HAPNAV_HAPTICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hapnav_haptics STATIC ${HAPNAV_HAPTICS_SOURCES})
target_include_directories(hapnav_haptics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hapnav_haptics PUBLIC Eigen3::Eigen PRIVATE hapnav_warnings)
