# hapnav_perception: cameras, offscreen rendering through EGL, region labelling, the 2D–3D voxel
# map and clicks (docs/design.md §2, §8). Uses haptics, OpenCV and OpenGL through EGL; knows no Bullet.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

file(GLOB HAPNAV_PERCEPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hapnav_perception STATIC ${HAPNAV_PERCEPTION_SOURCES})
hapnav_include_from_root(hapnav_perception)
target_include_directories(hapnav_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(hapnav_perception
  PUBLIC hapnav_haptics ${OpenCV_LIBS} OpenGL::OpenGL OpenGL::EGL
  PRIVATE $<BUILD_INTERFACE:hapnav_warnings>)
