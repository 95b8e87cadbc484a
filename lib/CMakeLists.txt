# The syntax tables shared by decoder and encoder (clause 7 and 9 tables, canonical output).
add_library(d3dmc_syntax STATIC
  syntax.cpp
  cabac_tables.cpp
  contexts.cpp
  vertex_map.cpp
  md5.cpp
  canonical.cpp
  trace_format.cpp)
target_include_directories(d3dmc_syntax PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
