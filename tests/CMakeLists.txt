# Tests: one executable per library module, the builder's own self-check,
# sample-file checks and an install test.  Everything runs under ctest.

# --- test support: the independent C3D builder and the fixed example -------
add_library(c3dgen STATIC support/c3dgen.c support/example.c)
target_include_directories(c3dgen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_options(c3dgen PRIVATE ${C3D_WARNINGS})
target_link_libraries(c3dgen PUBLIC m)

# build/mkexample: writes the example file (make run, CLI golden tests)
add_executable(mkexample support/mkexample.c)
target_compile_options(mkexample PRIVATE ${C3D_WARNINGS})
target_link_libraries(mkexample PRIVATE c3dgen)
set_target_properties(mkexample PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# --- unit tests ------------------------------------------------------------
# c3d_add_test(NAME [LABELS label...]): the unit tests are labelled
# "valgrind" (.ci/valgrind runs every test of that label under memcheck)
# unless NO_VALGRIND is given; "tsan" marks the tests that run the library
# on several threads (.ci/tsan builds and runs them under ThreadSanitizer).
function(c3d_add_test name)
  cmake_parse_arguments(T "NO_VALGRIND;TSAN" "" "" ${ARGN})
  set(labels unit)
  if(NOT T_NO_VALGRIND)
    list(APPEND labels valgrind)
  endif()
  if(T_TSAN)
    list(APPEND labels tsan)
  endif()
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${C3D_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    _POSIX_C_SOURCE=200809L
    C3D_SAMPLES_DIR="${C3D_SAMPLES_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE c3d_static c3dgen m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS "${labels}")
endfunction()

# The builder checked byte by byte against the spec, without the library.
add_executable(test_c3dgen test_c3dgen.c)
target_compile_options(test_c3dgen PRIVATE ${C3D_WARNINGS})
target_include_directories(test_c3dgen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_c3dgen PRIVATE c3dgen)
add_test(NAME test_c3dgen COMMAND test_c3dgen)
set_tests_properties(test_c3dgen PROPERTIES LABELS "unit;valgrind")

foreach(t test_numfmt test_header test_params test_data test_samples)
  c3d_add_test(${t})
endforeach()
# thousands of mutated files: natively and under ASan only
c3d_add_test(test_robust NO_VALGRIND)

# --- the example generator's command line ----------------------------------
add_test(NAME mkexample_variants
  COMMAND ${CMAKE_COMMAND} -DMKEXAMPLE=$<TARGET_FILE:mkexample>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mkexample-out
          -P ${CMAKE_CURRENT_SOURCE_DIR}/support/mkexample_test.cmake)

# --- install into a temporary prefix, build a program against it ----------
find_program(C3D_PKG_CONFIG NAMES pkg-config pkgconf)
find_program(C3D_SH NAMES sh)
add_test(NAME install_consumer
  COMMAND ${C3D_SH} ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh
          ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test
          ${CMAKE_COMMAND} ${CMAKE_C_COMPILER} "${C3D_PKG_CONFIG}"
          ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer "${C3D_SANITIZE}"
          ${CMAKE_CURRENT_BINARY_DIR}/mkexample-install.c3d $<TARGET_FILE:mkexample>
          ${PROJECT_SOURCE_DIR} "${Python3_EXECUTABLE}")
set_tests_properties(install_consumer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# --- make re-configures when an optional dependency comes or goes ----------
add_test(NAME make_reconfigure
  COMMAND ${C3D_SH} ${CMAKE_CURRENT_SOURCE_DIR}/install/reconfigure.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/reconfigure-test)
set_tests_properties(make_reconfigure PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# --- make deb: the packages unpacked into a scratch root and used ----------
# (a build of its own, without sanitizers: not registered in those builds)
if(NOT C3D_SANITIZE)
  add_test(NAME deb_packages
    COMMAND ${C3D_SH} ${CMAKE_CURRENT_SOURCE_DIR}/install/deb.sh ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/deb-test ${CMAKE_C_COMPILER}
            ${CMAKE_CURRENT_BINARY_DIR}/mkexample-deb.c3d $<TARGET_FILE:mkexample>
            ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer/main.c "${Python3_EXECUTABLE}")
  set_tests_properties(deb_packages PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# --- the CLI's tests (owned by the CLI work) -------------------------------
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()

# --- hostile input: mutations, OOM and I/O loops, bounds, strict mode ------
add_subdirectory(hostile)

# --- corpus test over the c3d.org samples (owned by the corpus work) -------
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/CMakeLists.txt)
  add_subdirectory(corpus)
endif()

# --- writer tests: create, edit, save (owned by the writer-test work) ------
# test_write_common.c decodes saved bytes on its own (layout rules of spec
# section 10); each program links it with the library and c3dgen.
foreach(t test_write_roundtrip test_write_convert test_write_new test_write_edit
          test_write_fs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
    add_executable(${t} ${t}.c test_write_common.c)
    target_compile_options(${t} PRIVATE ${C3D_WARNINGS})
    target_compile_definitions(${t} PRIVATE
      _POSIX_C_SOURCE=200809L
      C3D_SAMPLES_DIR="${C3D_SAMPLES_DIR}")
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
      ${PROJECT_SOURCE_DIR}/src) # c3d_testing.h
    target_link_libraries(${t} PRIVATE c3d_static c3dgen m)
    add_test(NAME ${t} COMMAND ${t})
    set_tests_properties(${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "unit;valgrind")
  endif()
endforeach()

# --- force platforms (owned by the force-platform work) --------------------
# Analytic plates of every supported type plus checks on the c3d.org samples
# (skipped, 77, without them).
c3d_add_test(test_forces)

# --- point kinds, units and subjects (owned by the point-kinds work) -------
# Files made from nothing with kind lists and subjects, unit conversion,
# edits; the Vicon samples (skipped, 77, without them).
c3d_add_test(test_kinds)

# --- analog integrity (owned by the analog-integrity work) -----------------
# Scaling table, keep-physical / rescale edits, integer plan, audit and raw
# reconstruction on synthetic files and the c3d.org samples (the sample
# tests skip without them).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_analog.c)
  c3d_add_test(test_analog)
endif()

# --- ROTATION data (6-DOF poses) ---------------------------------------------
# Files made from nothing in every encoding, round trips, edits, hostile blocks.
c3d_add_test(test_rotation)

# --- speed and scale (owned by the performance work) -----------------------
# Streams and partial reads against the full open (all doors, ranges,
# subsets, six encodings, samples); threaded decoding bit-identical to one
# thread.  Correctness only: nothing here is timed.
c3d_add_test(test_stream NO_VALGRIND)
foreach(t test_threads)
  c3d_add_test(${t} TSAN NO_VALGRIND)
  set_tests_properties(${t} PROPERTIES TIMEOUT 900)
endforeach()
# c3d_pool: reuse, fit, limit, freed under open handles, two threads.
c3d_add_test(test_pool TSAN)
c3d_add_test(test_api)
# processing: zero-lag filter and gap filling (docs/processing.md)
c3d_add_test(test_process)
# Derived arrays made on first request: once under concurrent first calls,
# NOMEM with a usable handle, edits before and after, non-finite points.
c3d_add_test(test_lazy TSAN NO_VALGRIND)
c3d_add_test(test_scan)

# --- the ABI: exported symbols against the header, abidiff against the ---
# --- recorded ABI (abi/libc3d.abi, updated on purpose: tools/api/abi.sh) ---
add_test(NAME abi_exports
  COMMAND ${C3D_SH} ${CMAKE_CURRENT_SOURCE_DIR}/abi/exports.sh $<TARGET_FILE:c3d_shared>
          ${PROJECT_SOURCE_DIR}/include/c3d.h)
set_tests_properties(abi_exports PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
# (the recorded ABI is the one of the normal build: not in sanitizer builds)
if(NOT C3D_SANITIZE)
  add_test(NAME abi_check
    COMMAND ${C3D_SH} ${PROJECT_SOURCE_DIR}/tools/api/abi.sh check $<TARGET_FILE:c3d_shared>
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(abi_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# --- the module graph of src/: data flows one way (docs/ARCHITECTURE.md) ---
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME module_graph
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/api/modgraph.py
            ${PROJECT_SOURCE_DIR}/src)
endif()

# --- one C dialect: every C source as .clang-format writes it ---------------
add_test(NAME format_check
  COMMAND ${C3D_SH} ${PROJECT_SOURCE_DIR}/tools/api/format.sh check ${PROJECT_SOURCE_DIR})
set_tests_properties(format_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
