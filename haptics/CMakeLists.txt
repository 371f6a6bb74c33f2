# hapnav_haptics: the numerical core. Eigen and the standard library only (docs/design.md §2).
file(GLOB HAPNAV_HAPTICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hapnav_haptics STATIC ${HAPNAV_HAPTICS_SOURCES})
hapnav_include_from_root(hapnav_haptics)
target_link_libraries(hapnav_haptics PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:hapnav_warnings>)
