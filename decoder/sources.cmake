# The normative decoder's sources, relative to this folder: the native build (CMakeLists.txt)
# and the WebAssembly build (web/CMakeLists.txt, which puts its own Draco binding in place of
# draco_decode.cpp) compile this one list.
set(D3DMC_DECODER_SOURCES
  affine_prediction.cpp
  bit_reader.cpp
  cabac_decoder.cpp
  coverage.cpp
  decode_error.cpp
  decoder.cpp
  draco_decode.cpp
  draco_header.cpp
  i_mesh_decoder.cpp
  octree_decoder.cpp
  p_mesh_decoder.cpp
  prediction_topology.cpp
  stream_source.cpp
  texcoord_decoder.cpp
  vertex_map_decoder.cpp)
