# A program outside hapnav's tree that uses the installed package:
#   cmake -S examples/embed -B build/embed -DCMAKE_PREFIX_PATH=<hapnav's install prefix>
#   cmake --build build/embed && build/embed/hapnav_embed VOLUME LABEL
cmake_minimum_required(VERSION 3.25)
project(hapnav_embed LANGUAGES C CXX)

find_package(hapnav 0.1 REQUIRED)

add_executable(hapnav_embed hapnav_embed.cc)
target_compile_features(hapnav_embed PRIVATE cxx_std_20)
target_link_libraries(hapnav_embed PRIVATE hapnav::haptics hapnav::sim_io)
