# Distortion and rate measures (paper section 3.1) and the d3dmc-metrics command line.
add_library(d3dmc_metrics STATIC metrics.cpp)
target_include_directories(d3dmc_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(d3dmc_metrics PUBLIC cxx_std_17)
target_link_libraries(d3dmc_metrics PUBLIC d3dmc_meshio)

add_executable(d3dmc-metrics d3dmc_metrics.cpp)
target_link_libraries(d3dmc-metrics PRIVATE d3dmc_metrics d3dmc_meshio d3dmc_cli)
