include(GoogleTest)

set(D3DMC_SAMPLE_DIR "${PROJECT_SOURCE_DIR}/samples")

function(d3dmc_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    D3DMC_SHARED_DATA="${D3DMC_SHARED_DATA}"
    D3DMC_SAMPLE_DIR="${D3DMC_SAMPLE_DIR}"
    D3DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    D3DMC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

d3dmc_test(meshio_test)
target_link_libraries(meshio_test PRIVATE d3dmc_meshio OpenMeshCore)
d3dmc_test(sequence_listing_test)
target_link_libraries(sequence_listing_test PRIVATE d3dmc_meshio)

d3dmc_test(bit_reader_test)
target_link_libraries(bit_reader_test PRIVATE d3dmc_decoder d3dmc_encoder)
d3dmc_test(cabac_test)
target_link_libraries(cabac_test PRIVATE d3dmc_decoder d3dmc_encoder)
d3dmc_test(codec_test)
target_link_libraries(codec_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio)
d3dmc_test(cli_test)
add_dependencies(cli_test d3dmc-enc d3dmc-dec)

add_test(NAME decoder_links_no_encoder_code
  COMMAND ${CMAKE_COMMAND} -DDECODER=$<TARGET_FILE:d3dmc-dec> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/check_decoder_symbols.cmake)
d3dmc_test(metrics_test)
target_link_libraries(metrics_test PRIVATE d3dmc_metrics)
d3dmc_test(rdo_test)
target_link_libraries(rdo_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio)
d3dmc_test(rd_search_test)
target_link_libraries(rd_search_test PRIVATE d3dmc_encoder)
d3dmc_test(tools_test)
target_link_libraries(tools_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio)
d3dmc_test(residual_tools_test)
target_link_libraries(residual_tools_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio)
d3dmc_test(affine_prediction_test)
target_link_libraries(affine_prediction_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio)
d3dmc_test(lean_header_test)
target_link_libraries(lean_header_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio ZLIB::ZLIB)
d3dmc_test(compact_header_test)
target_link_libraries(compact_header_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio ZLIB::ZLIB)
d3dmc_test(affine_key_test)
target_link_libraries(affine_key_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio ZLIB::ZLIB)
d3dmc_test(texcoord_test)
target_link_libraries(texcoord_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio ZLIB::ZLIB)
d3dmc_test(unit_size_test)
target_link_libraries(unit_size_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio ZLIB::ZLIB)
d3dmc_test(intra_switch_test)
target_link_libraries(intra_switch_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio)
d3dmc_test(spec_tables_test)
target_link_libraries(spec_tables_test PRIVATE d3dmc_syntax)
d3dmc_test(annex_b_test)
target_link_libraries(annex_b_test PRIVATE d3dmc_decoder)
# Linked to the coverage build of the decoder: the suite test also measures coverage.
d3dmc_test(conformance_suite_test)
target_link_libraries(conformance_suite_test PRIVATE d3dmc_decoder_coverage)
# The committed suite is exactly what the current encoder and decoder make.
add_test(NAME conformance_reproducible
  COMMAND d3dmc-make-conformance --check ${PROJECT_SOURCE_DIR}/conformance)
d3dmc_test(conformance_runner_test)
target_link_libraries(conformance_runner_test PRIVATE d3dmc_decoder)
add_dependencies(conformance_runner_test d3dmc-enc d3dmc-dec d3dmc-conformance)
d3dmc_test(eval_test)
target_link_libraries(eval_test PRIVATE d3dmc_eval)
d3dmc_test(decoder_robustness_test)
target_link_libraries(decoder_robustness_test PRIVATE d3dmc_decoder ZLIB::ZLIB)
d3dmc_test(proposal_test)
target_link_libraries(proposal_test PRIVATE d3dmc_eval)
d3dmc_test(vertex_map_test)
target_link_libraries(vertex_map_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio ZLIB::ZLIB)
d3dmc_test(lattice_choice_test)
target_link_libraries(lattice_choice_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio)
d3dmc_test(mesh_lattice_test)
target_link_libraries(mesh_lattice_test PRIVATE d3dmc_decoder d3dmc_encoder d3dmc_meshio)
d3dmc_test(hostile_stream_test)
target_link_libraries(hostile_stream_test PRIVATE d3dmc_decoder ZLIB::ZLIB)
d3dmc_test(input_errors_test)
target_link_libraries(input_errors_test PRIVATE d3dmc_encoder d3dmc_meshio)
add_dependencies(input_errors_test d3dmc-enc)
d3dmc_test(cli_output_test)
add_dependencies(cli_output_test d3dmc-enc d3dmc-dec)
# Every fuzz finding (fuzz/regressions/TARGET/) and the conformance streams through the harnesses.
foreach(target stream p_mesh i_mesh obj ply)
  add_test(NAME fuzz_regressions_${target}
    COMMAND replay_${target} ${PROJECT_SOURCE_DIR}/fuzz/regressions/${target} ${PROJECT_SOURCE_DIR}/conformance)
endforeach()
add_test(NAME fuzz_regressions_animation
  COMMAND replay_animation ${PROJECT_SOURCE_DIR}/fuzz/regressions/animation ${PROJECT_SOURCE_DIR}/tests/data)
d3dmc_test(sweep_parts_test)
target_link_libraries(sweep_parts_test PRIVATE d3dmc_eval)
d3dmc_test(cli_conventions_test)
add_dependencies(cli_conventions_test d3dmc-enc d3dmc-dec d3dmc-metrics d3dmc-bench d3dmc-info d3dmc-conformance
                 d3dmc-sweep d3dmc-report d3dmc-proposal)
d3dmc_test(api_test)
target_link_libraries(api_test PRIVATE d3dmc)
# The installed package (cmake --install to a prefix in the build tree) builds and runs examples/.
# Not in sanitizer builds: programs built without the sanitizers cannot load an instrumented
# library (api_test runs the library under them).
# The Python module (python/, pybind11 over the C++ API) is tested where it is built.
find_package(Python3 COMPONENTS Interpreter)
if(NOT D3DMC_SANITIZE)
  add_test(NAME installed_package_examples
    COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DDECODER=$<TARGET_FILE:d3dmc-dec> -DSTREAM=${PROJECT_SOURCE_DIR}/conformance/streams/GOM_B_1/stream.d3dmc
            -DPYTHON=$<$<TARGET_EXISTS:d3dmc_python>:${Python3_EXECUTABLE}>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
  if(TARGET d3dmc_python)
    add_test(NAME python_module
      COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=$<TARGET_FILE_DIR:d3dmc_python>
              ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_test.py $<TARGET_FILE:d3dmc-dec>
              ${PROJECT_SOURCE_DIR}/conformance/streams/GOM_B_1/stream.d3dmc)
  endif()
  set_tests_properties(installed_package_examples PROPERTIES RUN_SERIAL TRUE)
endif()
# BUILD_TESTING=OFF: the codec, its tools and the library configure without GoogleTest.
add_test(NAME configures_without_googletest
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${PROJECT_BINARY_DIR}/configure-without-gtest
          -DBUILD_TESTING=OFF -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_BUILD_TYPE=Release)
d3dmc_test(formats_test)
target_link_libraries(formats_test PRIVATE d3dmc_formats ZLIB::ZLIB LibLZMA::LibLZMA)
d3dmc_test(assimp_test)
target_link_libraries(assimp_test PRIVATE d3dmc_formats assimp::assimp)
add_dependencies(assimp_test d3dmc-enc d3dmc-dec)
d3dmc_test(cli_formats_test)
target_link_libraries(cli_formats_test PRIVATE d3dmc_formats)
add_dependencies(cli_formats_test d3dmc-enc d3dmc-dec)
d3dmc_test(streaming_test)
target_link_libraries(streaming_test PRIVATE d3dmc_encoder d3dmc_meshio)
# Assimp's own test models (Debian's assimp-testmodels): the Assimp reader on real files.
find_path(D3DMC_ASSIMP_MODELS Collada/box_nested_animation.dae PATHS /usr/share/assimp/models NO_DEFAULT_PATH)
if(D3DMC_ASSIMP_MODELS)
  d3dmc_test(assimp_models_test)
  target_link_libraries(assimp_models_test PRIVATE d3dmc_formats)
  target_compile_definitions(assimp_models_test PRIVATE D3DMC_ASSIMP_MODELS="${D3DMC_ASSIMP_MODELS}")
  add_dependencies(assimp_models_test d3dmc-enc d3dmc-dec)
else()
  message(WARNING "Assimp's test models were not found (no /usr/share/assimp/models/Collada/box_nested_animation.dae): "
                  "the tests of the Assimp reader on real files (assimp_models_test) are left out. "
                  "Install them with: apt-get install assimp-testmodels")
endif()
d3dmc_test(enc_input_test ${PROJECT_SOURCE_DIR}/encoder/enc_input.cpp)
target_link_libraries(enc_input_test PRIVATE d3dmc_encoder d3dmc_formats d3dmc_meshio ZLIB::ZLIB)
