# Programs that use the installed d3dmc package, as an application would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/d3dmc/is/installed
#   cmake --build build-examples
cmake_minimum_required(VERSION 3.20)
project(d3dmc_examples LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(d3dmc 1.0 CONFIG REQUIRED)

add_executable(decode_frames decode_frames.cpp)   # the shared library
target_link_libraries(decode_frames PRIVATE d3dmc::d3dmc)

add_executable(encode_wave encode_wave.cpp)
target_link_libraries(encode_wave PRIVATE d3dmc::d3dmc)

add_executable(decode_frames_static decode_frames.cpp)  # the static library
target_link_libraries(decode_frames_static PRIVATE d3dmc::d3dmc_static)

add_executable(decode_frames_c decode_frames.c)   # the C API
target_link_libraries(decode_frames_c PRIVATE d3dmc::d3dmc)
