# hapnav_sim: runners, files and the physics engine (DESIGN §2): Bullet, urdfdom, assimp,
# yaml-cpp and ITK's image IO come in here and nowhere below.
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONRRD ITKIONIFTI ITKIOMeta ITKDistanceMap)
# NIfTI-2 through Debian's nifticlib 3 (libnifti2-dev; ITK 5.2 reads only NIfTI-1). Its CMake
# package (NIFTIConfig.cmake) names tools and paths Debian does not ship, so find the files.
# Linked statically with its symbols kept out of the executables' dynamic tables: libnifti2 and
# ITK's bundled niftiio export the same C names (nifti_image_read, nifti_image_free, znzopen, …)
# for different structs, and as shared libraries whichever loaded first would serve both.
find_path(HAPNAV_NIFTI2_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(HAPNAV_NIFTI2_LIBRARY NAMES libnifti2.a REQUIRED)
find_library(HAPNAV_ZNZ_LIBRARY NAMES libznz.a REQUIRED)
find_package(ZLIB REQUIRED)

file(GLOB HAPNAV_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hapnav_sim STATIC ${HAPNAV_SIM_SOURCES})
target_include_directories(hapnav_sim PUBLIC ${PROJECT_SOURCE_DIR})
# Third-party headers as system headers, so that their warnings do not trip -Werror.
target_include_directories(hapnav_sim SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS} ${ITK_INCLUDE_DIRS})
# nifticlib's directory first: ITK's include directory holds its own, older znzlib.h and nifti1.h.
target_include_directories(hapnav_sim SYSTEM BEFORE PUBLIC ${HAPNAV_NIFTI2_INCLUDE_DIR})
# nifticlib ahead of ITK on the link line, so that its archive serves hapnav's nifti_* calls.
target_link_libraries(hapnav_sim
  PUBLIC ${HAPNAV_NIFTI2_LIBRARY} ${HAPNAV_ZNZ_LIBRARY} ZLIB::ZLIB
         hapnav_haptics hapnav_perception fmt::fmt ${BULLET_LIBRARIES} urdfdom::urdfdom_model assimp::assimp yaml-cpp ${ITK_LIBRARIES}
  PRIVATE hapnav_warnings)
target_link_options(hapnav_sim INTERFACE "LINKER:--exclude-libs,libnifti2.a:libznz.a")
