# Output handling shared by the command-line tools (no codec code).
add_library(d3dmc_cli STATIC output_files.cpp)
target_include_directories(d3dmc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d3dmc_cli PUBLIC d3dmc_meshio)

# The version --version prints (the project's).
target_compile_definitions(d3dmc_cli PUBLIC D3DMC_TOOL_VERSION="${PROJECT_VERSION}")
