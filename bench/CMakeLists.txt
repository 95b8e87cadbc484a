# Benchmarks print figures; they are not tests. Run: build/bench/d3dmc-bench [folder] [repeats]
add_executable(d3dmc-bench codec_bench.cpp)
target_link_libraries(d3dmc-bench PRIVATE d3dmc_encoder d3dmc_decoder d3dmc_meshio d3dmc_cli)
target_compile_definitions(d3dmc-bench PRIVATE D3DMC_SHARED_DATA="${D3DMC_SHARED_DATA}"
                                               D3DMC_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/samples"
                                               D3DMC_DECODER="$<TARGET_FILE:d3dmc-dec>"
                                               D3DMC_ENCODER="$<TARGET_FILE:d3dmc-enc>")
add_dependencies(d3dmc-bench d3dmc-dec d3dmc-enc)
add_executable(d3dmc-imesh-bench imesh_order_bench.cpp)
target_link_libraries(d3dmc-imesh-bench PRIVATE d3dmc_encoder d3dmc_meshio)
target_compile_definitions(d3dmc-imesh-bench PRIVATE D3DMC_SHARED_DATA="${D3DMC_SHARED_DATA}")
# The hostile cases of the robustness work: exit status, time and peak memory of each.
add_executable(d3dmc-robustness-bench robustness_bench.cpp)
target_link_libraries(d3dmc-robustness-bench PRIVATE d3dmc_encoder d3dmc_meshio ZLIB::ZLIB)
# Long sequences and a large mesh: peak memory and time of the encoder and decoder processes.
add_executable(d3dmc-scale-bench scale_bench.cpp)
add_dependencies(d3dmc-scale-bench d3dmc-enc d3dmc-dec)
# The decoder core on given streams, interleaved, as ratios to the first.
add_executable(d3dmc-decode-bench decode_bench.cpp)
target_link_libraries(d3dmc-decode-bench PRIVATE d3dmc_decoder d3dmc_encoder)
