# The conformance runner, and one ctest per folder of the suite checked with the reference decoder.
add_executable(d3dmc-conformance
  runner/main.cpp
  runner/process.cpp
  runner/records.cpp
  runner/reference.cpp
  runner/report.cpp
  runner/suite.cpp)
target_link_libraries(d3dmc-conformance PRIVATE d3dmc_decoder d3dmc_syntax d3dmc_cli)
# The defaults: this folder as the suite, the d3dmc-dec of this build as the decoder.
target_compile_definitions(d3dmc-conformance PRIVATE
  D3DMC_CONFORMANCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  D3DMC_REFERENCE_DECODER="$<TARGET_FILE:d3dmc-dec>")
add_dependencies(d3dmc-conformance d3dmc-dec)

# Folders are globbed, not listed, so a new stream is a new test; CONFIGURE_DEPENDS re-globs at
# build time. Every folder is registered, even an incomplete one, so that it shows as an error.
file(GLOB conformance_stream_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/streams/*")
file(GLOB conformance_reject_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/reject/*")
set(conformance_stream_names "")
foreach(dir IN LISTS conformance_stream_dirs)
  get_filename_component(name "${dir}" NAME)
  # The runner skips hidden folders too.
  if(IS_DIRECTORY "${dir}" AND NOT name MATCHES "^[.]")
    list(APPEND conformance_stream_names "${name}")
    add_test(NAME conformance.${name} COMMAND d3dmc-conformance --only streams/${name})
    set_tests_properties(conformance.${name} PROPERTIES TIMEOUT 300 LABELS conformance)
  endif()
endforeach()
foreach(dir IN LISTS conformance_reject_dirs)
  get_filename_component(name "${dir}" NAME)
  if(IS_DIRECTORY "${dir}" AND NOT name MATCHES "^[.]")
    # A reject folder named like a stream folder keeps its test name distinct.
    if(name IN_LIST conformance_stream_names)
      set(test_name conformance.reject.${name})
    else()
      set(test_name conformance.${name})
    endif()
    add_test(NAME ${test_name} COMMAND d3dmc-conformance --only reject/${name})
    set_tests_properties(${test_name} PROPERTIES TIMEOUT 300 LABELS conformance)
  endif()
endforeach()
