# The installed package as an application sees it: cmake --install to a prefix inside the build
# tree, the examples/ programs configured and built against it (find_package(d3dmc), shared and
# static) and with pkg-config, then run and compared with d3dmc-dec.
#   cmake -DBINARY_DIR=... -DSOURCE_DIR=... -DDECODER=... -DSTREAM=... -P package_test.cmake
set(work "${BINARY_DIR}/package-test")
set(prefix "${work}/prefix")
file(REMOVE_RECURSE "${work}")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "failed (${result}): ${command}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

run("${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${prefix}")
foreach(file include/d3dmc/decoder.h include/d3dmc/encoder.h include/d3dmc/d3dmc.h include/d3dmc/version.h
             bin/d3dmc-dec bin/d3dmc-enc bin/d3dmc-info bin/d3dmc-metrics)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "cmake --install did not install ${file}")
  endif()
endforeach()
file(GLOB_RECURSE shared "${prefix}/lib*/libd3dmc.so")
file(GLOB_RECURSE static "${prefix}/lib*/libd3dmc.a")
file(GLOB_RECURSE pc "${prefix}/lib*/pkgconfig/d3dmc.pc")
if(NOT shared OR NOT static OR NOT pc)
  message(FATAL_ERROR "cmake --install installed no libd3dmc.so, libd3dmc.a or d3dmc.pc: '${shared}' '${static}' '${pc}'")
endif()
get_filename_component(libdir "${shared}" DIRECTORY)
get_filename_component(pcdir "${pc}" DIRECTORY)

# The shared library exports the public API only.
run(nm -D --defined-only -C "${shared}")
string(REGEX MATCHALL "\n[0-9a-f]+ [TW] [^\n]+" symbols "\n${run_output}")
foreach(symbol IN LISTS symbols)
  if(NOT symbol MATCHES "d3dmc::api_v1::|d3dmc_")
    message(FATAL_ERROR "libd3dmc.so exports a symbol outside the public API:${symbol}")
  endif()
endforeach()

run("${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples" -B "${work}/examples" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_BUILD_TYPE=Release)
run("${CMAKE_COMMAND}" --build "${work}/examples")

# The frames of the C++ example, shared and static, against the decoder's own lines.
run("${work}/examples/decode_frames" "${STREAM}")
set(cpp "${run_output}")
run("${work}/examples/decode_frames_static" "${STREAM}")
if(NOT run_output STREQUAL cpp)
  message(FATAL_ERROR "the static and the shared library decode differently:\n${cpp}\n${run_output}")
endif()
run("${DECODER}" "${STREAM}")
string(REGEX MATCHALL "frame +[0-9]+ +time +[0-9]+ +md5 [0-9a-f]+" expected "${run_output}")
string(REGEX MATCHALL "frame [0-9]+ time [0-9]+ [IP] vertices [0-9]+ faces [0-9]+ md5 [0-9a-f]+" got "${cpp}")
list(LENGTH expected count)
list(LENGTH got got_count)
if(count EQUAL 0 OR NOT count EQUAL got_count)
  message(FATAL_ERROR "d3dmc-dec printed ${count} frames, the example ${got_count}:\n${cpp}")
endif()
foreach(i RANGE 1 ${count})
  math(EXPR at "${i} - 1")
  list(GET expected ${at} e)
  list(GET got ${at} g)
  string(REGEX REPLACE " +" " " e "${e}")
  string(REGEX REPLACE " [IP] vertices [0-9]+ faces [0-9]+" "" g "${g}")
  if(NOT e STREQUAL g)
    message(FATAL_ERROR "frame ${at}: d3dmc-dec '${e}', the example '${g}'")
  endif()
endforeach()
if(NOT cpp MATCHES "^version 1\\.[0-2] frames ${count} ")
  message(FATAL_ERROR "the header line does not give the version and ${count} frames:\n${cpp}")
endif()

# The C API prints the same but for the MD5.
string(REGEX REPLACE " md5 [0-9a-f]+" "" cpp_without_md5 "${cpp}")
run("${work}/examples/decode_frames_c" "${STREAM}")
if(NOT run_output STREQUAL cpp_without_md5)
  message(FATAL_ERROR "the C API decodes differently:\n${cpp_without_md5}\n${run_output}")
endif()

# pkg-config: the C example compiled and linked by the flags of d3dmc.pc alone.
set(ENV{PKG_CONFIG_PATH} "${pcdir}")
run(pkg-config --cflags --libs d3dmc)
string(STRIP "${run_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(cc -o "${work}/decode_frames_pc" "${SOURCE_DIR}/examples/decode_frames.c" ${flags} "-Wl,-rpath,${libdir}")
run("${work}/decode_frames_pc" "${STREAM}")
if(NOT run_output STREQUAL cpp_without_md5)
  message(FATAL_ERROR "the program built with pkg-config decodes differently:\n${run_output}")
endif()

# The encoder API: a sequence encoded, decoded and checked by the example, and by d3dmc-dec.
run("${work}/examples/encode_wave" "${work}/wave.d3dmc")
run("${DECODER}" "${work}/wave.d3dmc" --verify -q)

# The installed Python module finds the installed library by itself.
if(PYTHON)
  file(GLOB_RECURSE module "${prefix}/*/d3dmc.cpython*.so")
  if(NOT module)
    message(FATAL_ERROR "cmake --install did not install the Python module d3dmc")
  endif()
  list(GET module 0 module)
  get_filename_component(module_dir "${module}" DIRECTORY)
  set(ENV{PYTHONPATH} "${module_dir}")
  run("${PYTHON}" "${SOURCE_DIR}/tests/python_test.py" "${DECODER}" "${STREAM}")
endif()
message(STATUS "installed package: examples built and run")
