cmake_minimum_required(VERSION 3.20)
project(d3dmc VERSION 1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(ZLIB REQUIRED)
# Compressed frames (.xz) for meshio; glTF input and output use the header-only tinygltf and
# nlohmann-json (found by their headers, meshio/CMakeLists.txt).
find_package(LibLZMA REQUIRED)
find_package(Threads REQUIRED)
find_package(draco CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
# BUILD_TESTING (on by default): the test suite, which needs GoogleTest; off, the codec, its
# tools and the library build without it.
include(CTest)
if(BUILD_TESTING)
  find_package(GTest CONFIG REQUIRED)
endif()
include(GNUInstallDirs)
# Every library position independent: they are linked into the shared library too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Draco's CMake package names its static target draco::draco_static and its include dir
# only through the target; link the static library so the binaries stand alone.
if(TARGET draco::draco_static)
  set(D3DMC_DRACO draco::draco_static)
else()
  set(D3DMC_DRACO draco::draco)
endif()

# -DD3DMC_SANITIZE=ON: everything built with AddressSanitizer and UndefinedBehaviorSanitizer.
option(D3DMC_SANITIZE "Build with ASan and UBSan" OFF)
if(D3DMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# -DD3DMC_FUZZ=ON (with clang): only the decoder, the mesh readers and the libFuzzer targets.
option(D3DMC_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(D3DMC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(lib)
  add_subdirectory(meshio)
  add_subdirectory(cli)
  add_subdirectory(decoder)
  add_subdirectory(fuzz)
  return()
endif()

set(D3DMC_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the real test sequences")

add_subdirectory(lib)
add_subdirectory(meshio)
add_subdirectory(cli)
add_subdirectory(metrics)
add_subdirectory(decoder)
add_subdirectory(encoder)
add_subdirectory(eval)
add_subdirectory(conformance/generator)
add_subdirectory(api)
add_subdirectory(python)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(conformance)
add_subdirectory(bench)
add_subdirectory(fuzz)

include(cmake/CheckDecoderIndependence.cmake)
include(cmake/Install.cmake)
