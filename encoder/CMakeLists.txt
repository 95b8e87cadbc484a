# The informative encoder, with its own reconstruction loop.
add_library(d3dmc_encoder STATIC
  bit_writer.cpp
  cabac_encoder.cpp
  stream_writer.cpp
  intra_coder.cpp
  texcoord_coder.cpp
  vertex_map_coder.cpp
  octree_plan.cpp
  fixed_planner.cpp
  rate_model.cpp
  sequence_layout.cpp
  rd_planner.cpp
  rd_sweep.cpp
  rd_cell_plan.cpp
  rd_trilinear.cpp
  rate_control.cpp
  neighbourhood.cpp
  spatial_prediction.cpp
  affine_fit.cpp
  p_mesh_coder.cpp
  lattice.cpp
  outliers.cpp
  coding_tools.cpp
  mesh_lattice.cpp
  gom_decision.cpp
  encoder.cpp
  report.cpp)
target_include_directories(d3dmc_encoder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d3dmc_encoder PUBLIC d3dmc_syntax d3dmc_meshio d3dmc_metrics PRIVATE ${D3DMC_DRACO} ZLIB::ZLIB Threads::Threads)

add_executable(d3dmc-enc d3dmc_enc.cpp enc_input.cpp enc_usage.cpp)
target_link_libraries(d3dmc-enc PRIVATE d3dmc_encoder d3dmc_formats d3dmc_cli ZLIB::ZLIB)
