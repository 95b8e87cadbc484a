# The embeddable library: public headers in include/d3dmc/, one shared and one static library,
# both named d3dmc. The shared library exports only the public API (exports.map); the static
# one, libd3dmc.a, holds the codec's internal libraries too, so it links on its own with Draco,
# zlib and threads.
configure_file(include/d3dmc/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/d3dmc/version.h @ONLY)

set(D3DMC_API_SOURCES decoder_api.cpp encoder_api.cpp c_api.cpp)
set(D3DMC_API_INTERNAL d3dmc_decoder d3dmc_encoder d3dmc_syntax d3dmc_meshio d3dmc_metrics)

function(d3dmc_api_target name type)
  add_library(${name} ${type} ${D3DMC_API_SOURCES})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME d3dmc)
endfunction()

d3dmc_api_target(d3dmc SHARED)
set_target_properties(d3dmc PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# The internal libraries (built position independent) and Draco's archive are linked in.
target_link_libraries(d3dmc PRIVATE ${D3DMC_API_INTERNAL})
target_link_options(d3dmc PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map -Wl,--no-undefined)
set_target_properties(d3dmc PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)

# The static library: the public API's objects, then every internal archive merged into
# libd3dmc.a (GNU ar's MRI script).
add_library(d3dmc_api_objects STATIC ${D3DMC_API_SOURCES})
target_include_directories(d3dmc_api_objects PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(d3dmc_api_objects PRIVATE ${D3DMC_API_INTERNAL})
set(D3DMC_STATIC_ARCHIVE ${CMAKE_CURRENT_BINARY_DIR}/static/libd3dmc.a)
set(merge_inputs $<TARGET_FILE:d3dmc_api_objects>)
foreach(lib IN LISTS D3DMC_API_INTERNAL)
  string(APPEND merge_inputs ",$<TARGET_FILE:${lib}>")
endforeach()
add_custom_command(OUTPUT ${D3DMC_STATIC_ARCHIVE}
  COMMAND ${CMAKE_COMMAND} -DAR=${CMAKE_AR} -DOUTPUT=${D3DMC_STATIC_ARCHIVE} "-DINPUTS=${merge_inputs}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/merge_archives.cmake
  DEPENDS d3dmc_api_objects ${D3DMC_API_INTERNAL} ${CMAKE_CURRENT_SOURCE_DIR}/merge_archives.cmake
  COMMENT "Merging the static library libd3dmc.a" VERBATIM)
add_custom_target(d3dmc_static ALL DEPENDS ${D3DMC_STATIC_ARCHIVE})
set(D3DMC_STATIC_ARCHIVE ${D3DMC_STATIC_ARCHIVE} PARENT_SCOPE)
