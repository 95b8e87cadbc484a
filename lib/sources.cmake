# The syntax tables' sources, relative to this folder, for the native build (CMakeLists.txt) and
# the WebAssembly build (web/CMakeLists.txt).
set(D3DMC_SYNTAX_SOURCES
  syntax.cpp
  cabac_tables.cpp
  contexts.cpp
  vertex_map.cpp
  md5.cpp
  canonical.cpp
  trace_format.cpp)
