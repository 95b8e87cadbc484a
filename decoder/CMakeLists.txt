# The normative decoder: it links the syntax tables and Draco, never encoder code
# (cmake/CheckDecoderIndependence.cmake and the decoder_links_no_encoder_code test enforce it).
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)

add_library(d3dmc_decoder STATIC ${D3DMC_DECODER_SOURCES})
target_include_directories(d3dmc_decoder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d3dmc_decoder PUBLIC d3dmc_syntax PRIVATE ${D3DMC_DRACO} ZLIB::ZLIB)

add_executable(d3dmc-dec d3dmc_dec.cpp)
target_link_libraries(d3dmc-dec PRIVATE d3dmc_decoder d3dmc_formats d3dmc_cli)

# The coverage build mode: the same decoder recording what each decode reaches (--coverage FILE).
add_library(d3dmc_decoder_coverage STATIC ${D3DMC_DECODER_SOURCES})
target_include_directories(d3dmc_decoder_coverage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(d3dmc_decoder_coverage PUBLIC D3DMC_COVERAGE=1)
target_link_libraries(d3dmc_decoder_coverage PUBLIC d3dmc_syntax PRIVATE ${D3DMC_DRACO} ZLIB::ZLIB)

add_executable(d3dmc-dec-coverage d3dmc_dec.cpp)
target_link_libraries(d3dmc-dec-coverage PRIVATE d3dmc_decoder_coverage d3dmc_formats d3dmc_cli)

# What a stream holds, from its units and headers alone.
add_executable(d3dmc-info d3dmc_info.cpp)
target_link_libraries(d3dmc-info PRIVATE d3dmc_decoder d3dmc_cli ZLIB::ZLIB)
