# The WebAssembly build of the normative decoder: the same decoder/ and lib/ sources as the
# native build, with Draco's WebAssembly decoder (npm's draco3d) in place of the C++ library
# (src/draco_decode_wasm.cpp for decoder/draco_decode.cpp) and a CRC-32 in place of zlib's.
# Configure with emcmake (scripts/web.sh build); the output, with the JavaScript module, the
# three.js loader and the viewer, is the folder dist/ of the build tree.
cmake_minimum_required(VERSION 3.20)
project(d3dmc_web LANGUAGES CXX)

if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "web/ is built with emscripten: emcmake cmake -S web -B build/web (scripts/web.sh build)")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

get_filename_component(D3DMC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
include(${D3DMC_ROOT}/lib/sources.cmake)
include(${D3DMC_ROOT}/decoder/sources.cmake)
list(REMOVE_ITEM D3DMC_DECODER_SOURCES draco_decode.cpp)
list(TRANSFORM D3DMC_SYNTAX_SOURCES PREPEND ${D3DMC_ROOT}/lib/)
list(TRANSFORM D3DMC_DECODER_SOURCES PREPEND ${D3DMC_ROOT}/decoder/)

set(D3DMC_WASM_EXPORTS
  _malloc _free _d3dmc_wasm_open _d3dmc_wasm_error_kind _d3dmc_wasm_error_message _d3dmc_wasm_error_where
  _d3dmc_wasm_header _d3dmc_wasm_next _d3dmc_wasm_frame _d3dmc_wasm_frame_lattice _d3dmc_wasm_frame_positions
  _d3dmc_wasm_frame_faces _d3dmc_wasm_frame_md5 _d3dmc_wasm_take_trace _d3dmc_wasm_close
  _d3dmc_wasm_frame_leaves _d3dmc_wasm_mesh_unit_bytes _d3dmc_wasm_frame_has_texcoords
  _d3dmc_wasm_frame_texcoord_count _d3dmc_wasm_frame_texcoord_values _d3dmc_wasm_frame_texcoord_corners
  _d3dmc_wasm_frame_texcoord_lattice)
list(JOIN D3DMC_WASM_EXPORTS "," exports)

add_executable(d3dmc_wasm ${D3DMC_SYNTAX_SOURCES} ${D3DMC_DECODER_SOURCES}
  src/draco_decode_wasm.cpp src/crc32.cpp src/d3dmc_wasm.cpp)
target_include_directories(d3dmc_wasm PRIVATE ${D3DMC_ROOT}/lib ${D3DMC_ROOT}/decoder src/zlib)
# Exceptions are the decoder's error path: WebAssembly's own exception handling costs nothing
# until one is thrown (node 18+, Chromium 95+).
target_compile_options(d3dmc_wasm PRIVATE -O3 -fwasm-exceptions -Wall -Wextra)
target_link_options(d3dmc_wasm PRIVATE -O3 -fwasm-exceptions
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createD3dmcWasm -sENVIRONMENT=web
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sFILESYSTEM=0
  -sEXPORTED_FUNCTIONS=${exports} -sEXPORTED_RUNTIME_METHODS=UTF8ToString)
set(D3DMC_DIST ${CMAKE_CURRENT_BINARY_DIR}/dist)
set_target_properties(d3dmc_wasm PROPERTIES SUFFIX .mjs RUNTIME_OUTPUT_DIRECTORY ${D3DMC_DIST})

# The JavaScript of web/lib and web/viewer, and Draco's decoder, next to the module.
file(GLOB D3DMC_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.js ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*)
set(D3DMC_DRACO_JS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/draco3d)
if(NOT EXISTS ${D3DMC_DRACO_JS}/draco_decoder_nodejs.js)
  message(FATAL_ERROR "web/node_modules/draco3d is missing: run npm ci in web/ (scripts/web.sh build does)")
endif()
# In dist/, .js files are ES modules (package.json) and Draco's CommonJS decoder is a .cjs.
set(copied ${D3DMC_DIST}/package.json)
add_custom_command(OUTPUT ${D3DMC_DIST}/package.json
                   COMMAND ${CMAKE_COMMAND} -E echo "{\"type\": \"module\"}" > ${D3DMC_DIST}/package.json VERBATIM)
foreach(file IN LISTS D3DMC_WEB_FILES ITEMS ${D3DMC_DRACO_JS}/draco_decoder_nodejs.js ${D3DMC_DRACO_JS}/draco_decoder.wasm)
  get_filename_component(name ${file} NAME)
  if(name STREQUAL "draco_decoder_nodejs.js")
    set(name draco_decoder.cjs)
  endif()
  add_custom_command(OUTPUT ${D3DMC_DIST}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${file} ${D3DMC_DIST}/${name}
                     DEPENDS ${file} VERBATIM)
  list(APPEND copied ${D3DMC_DIST}/${name})
endforeach()
add_custom_target(d3dmc_web_files ALL DEPENDS ${copied})

# The npm packages (three for the loader and the viewer) as dist/node_modules: node resolves
# `import 'three'` through it, and the viewer's import map points into it.
file(MAKE_DIRECTORY ${D3DMC_DIST})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/node_modules ${D3DMC_DIST}/node_modules SYMBOLIC)
