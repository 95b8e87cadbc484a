# Strict OBJ and PLY readers and writers of our own: OpenMesh 9 passes PLY doubles through float
# and accepts broken input silently, so it serves only as the interoperability check in the tests.
# Frames may be gzip- or xz-compressed (zlib, liblzma).
add_library(d3dmc_meshio STATIC mesh_io.cpp obj_reader.cpp ply_reader.cpp mesh_writer.cpp frame_sequence.cpp
            compressed.cpp)
target_include_directories(d3dmc_meshio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(d3dmc_meshio PUBLIC cxx_std_17)
target_link_libraries(d3dmc_meshio PRIVATE ZLIB::ZLIB LibLZMA::LibLZMA)

# Animation files (glTF 2.0 through tinygltf and nlohmann-json, MD2, PC2 and MDD point caches, VRML97 interpolators,
# Collada, FBX, MD5 and others through Assimp), for the command-line
# tools and the tests; the embeddable library does not link it.
# tinygltf is used as a header-only library (its implementation compiled into tinygltf_build.cpp).
add_library(d3dmc_formats STATIC animation_io.cpp gltf_reader.cpp gltf_animation.cpp gltf_writer.cpp md2_reader.cpp
            point_cache.cpp vrml_io.cpp tinygltf_build.cpp bake.cpp assimp_reader.cpp)
target_link_libraries(d3dmc_formats PUBLIC d3dmc_meshio PRIVATE assimp::assimp)
find_path(D3DMC_TINYGLTF_INCLUDE tiny_gltf.h REQUIRED)
find_path(D3DMC_NLOHMANN_JSON_INCLUDE nlohmann/json.hpp REQUIRED)
target_include_directories(d3dmc_formats PRIVATE ${D3DMC_TINYGLTF_INCLUDE} ${D3DMC_NLOHMANN_JSON_INCLUDE})
