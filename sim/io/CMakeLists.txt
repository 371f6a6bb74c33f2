# Files in: YAML, meshes through assimp, label volumes through ITK and nifticlib, label tables;
# files out: meshes and volumes.
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONRRD ITKIONIFTI ITKIOMeta)
# NIfTI-2 through Debian's nifticlib 3 (libnifti2-dev; ITK 5.2 reads only NIfTI-1). Its CMake
# package (NIFTIConfig.cmake) names tools and paths Debian does not ship, so find the files.
# Linked statically with its symbols kept out of the executables' dynamic tables: libnifti2 and
# ITK's bundled niftiio export the same C names (nifti_image_read, nifti_image_free, znzopen, …)
# for different structs, and as shared libraries whichever loaded first would serve both.
find_path(HAPNAV_NIFTI2_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(HAPNAV_NIFTI2_LIBRARY NAMES libnifti2.a REQUIRED)
find_library(HAPNAV_ZNZ_LIBRARY NAMES libznz.a REQUIRED)
find_package(ZLIB REQUIRED)

hapnav_add_sim_package(io
  PUBLIC hapnav_sim_common hapnav_haptics
  PRIVATE yaml-cpp assimp::assimp)
# Third-party headers as system headers, so that their warnings do not trip -Werror; nifticlib's
# directory first: ITK's include directory holds its own, older znzlib.h and nifti1.h.
target_include_directories(hapnav_sim_io SYSTEM BEFORE PRIVATE ${HAPNAV_NIFTI2_INCLUDE_DIR})
target_include_directories(hapnav_sim_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
# nifticlib ahead of ITK on the link line, so that its archive serves hapnav's nifti_* calls.
target_link_libraries(hapnav_sim_io PRIVATE ${HAPNAV_NIFTI2_LIBRARY} ${HAPNAV_ZNZ_LIBRARY} ZLIB::ZLIB ${ITK_LIBRARIES})
target_link_options(hapnav_sim_io INTERFACE "LINKER:--exclude-libs,libnifti2.a:libznz.a")
