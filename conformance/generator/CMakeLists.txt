# The conformance stream generator (informative: it uses the encoder and its overrides).
add_executable(d3dmc-make-conformance make_conformance.cpp synthetic_meshes.cpp vertex_map_cases.cpp mesh_lattice_cases.cpp prediction_tool_cases.cpp lean_header_cases.cpp compact_header_cases.cpp affine_key_cases.cpp texcoord_cases.cpp stream_edit.cpp errata_cases.cpp)
target_link_libraries(d3dmc-make-conformance PRIVATE d3dmc_encoder d3dmc_decoder d3dmc_meshio ZLIB::ZLIB)
target_compile_definitions(d3dmc-make-conformance PRIVATE D3DMC_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/samples")
