# The syntax tables shared by decoder and encoder (clause 7 and 9 tables, canonical output).
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_library(d3dmc_syntax STATIC ${D3DMC_SYNTAX_SOURCES})
target_include_directories(d3dmc_syntax PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
