# Strict OBJ and PLY readers and writers of our own: OpenMesh 9 passes PLY doubles through float
# and accepts broken input silently, so it serves only as the interoperability check in the tests.
add_library(d3dmc_meshio STATIC mesh_io.cpp obj_reader.cpp ply_reader.cpp mesh_writer.cpp frame_sequence.cpp)
target_include_directories(d3dmc_meshio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(d3dmc_meshio PUBLIC cxx_std_17)
