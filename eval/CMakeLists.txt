# Evaluation tools: the RD sweep over common test conditions, Bjøntegaard deltas, RD plots and
# the baselines (Draco, meshopt, zlib) the d3dmc variants are compared with.
find_package(meshoptimizer CONFIG REQUIRED)

add_library(d3dmc_eval STATIC
  ctc_config.cpp
  pchip.cpp
  bjontegaard.cpp
  lattice_quantizer.cpp
  deflate.cpp
  deflated_stream.cpp
  draco_mesh_util.cpp
  draco_static_baseline.cpp
  draco_keyframe_baseline.cpp
  meshopt_baseline.cpp
  zlib_delta_baseline.cpp
  connectivity_check.cpp
  point_runner.cpp
  sweep.cpp
  results_csv.cpp
  bd_table.cpp
  svg_plot.cpp
  rd_plots.cpp
  results_page.cpp
  famc_anchors.cpp
  proposal.cpp
  proposal_page.cpp)
target_include_directories(d3dmc_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d3dmc_eval
  PUBLIC d3dmc_encoder d3dmc_decoder d3dmc_metrics d3dmc_meshio
  PRIVATE ${D3DMC_DRACO} meshoptimizer::meshoptimizer ZLIB::ZLIB Threads::Threads)

add_executable(d3dmc-sweep d3dmc_sweep.cpp)
target_link_libraries(d3dmc-sweep PRIVATE d3dmc_eval d3dmc_cli)

add_executable(d3dmc-report d3dmc_report.cpp)
target_link_libraries(d3dmc-report PRIVATE d3dmc_eval d3dmc_cli)

add_executable(d3dmc-proposal d3dmc_proposal.cpp)
target_link_libraries(d3dmc-proposal PRIVATE d3dmc_eval d3dmc_cli)
