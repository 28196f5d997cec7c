# Hostile input: mutation of the sample files, allocation failures, I/O
# failures, memory bounded by the input, strict mode.  Each links the fuzz
# targets' checker (fuzz/fuzz_check.c) so that what opens is walked and
# checked the same way the fuzzers do.  See SECURITY.md.
foreach(t test_mutate test_oom test_io test_bounds test_strict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
    add_executable(${t} ${t}.c)
    target_compile_options(${t} PRIVATE ${C3D_WARNINGS})
    target_compile_definitions(${t} PRIVATE
      _POSIX_C_SOURCE=200809L
      C3D_SAMPLES_DIR="${C3D_SAMPLES_DIR}")
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
    target_link_libraries(${t} PRIVATE c3dfuzz c3d_static c3dgen m)
    if(EXISTS ${PROJECT_SOURCE_DIR}/src/forces.c)
      target_compile_definitions(${t} PRIVATE FZ_HAVE_PLATES=1)
    endif()
    add_test(NAME ${t} COMMAND ${t})
    # the OOM, I/O and strict loops also under valgrind (.ci/valgrind)
    if(t MATCHES "^test_(oom|io|strict)$")
      set_tests_properties(${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS "hostile;valgrind")
    else()
      set_tests_properties(${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS hostile)
    endif()
  endif()
endforeach()

# Saves onto symlinks, special files, hard links, long names, and saves
# interrupted by signals (c3d_save_path, c3d_replace_*).
add_executable(test_save_target test_save_target.c ${PROJECT_SOURCE_DIR}/tests/test_write_common.c)
target_compile_options(test_save_target PRIVATE ${C3D_WARNINGS})
target_compile_definitions(test_save_target PRIVATE _POSIX_C_SOURCE=200809L
  C3D_SAMPLES_DIR="${C3D_SAMPLES_DIR}")
target_include_directories(test_save_target PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_save_target PRIVATE c3d_static c3dgen m)
add_test(NAME test_save_target COMMAND test_save_target)
set_tests_properties(test_save_target PROPERTIES TIMEOUT 120 LABELS hostile)

# The same through c3dtool: special targets, links, long names, the lock of
# in-place edits (--no-wait, --break-links).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME hostile_saves
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/savetest.py
            $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample>
            ${CMAKE_CURRENT_BINARY_DIR}/saves)
  set_tests_properties(hostile_saves PROPERTIES TIMEOUT 600 LABELS hostile)
endif()

# Time bounded by the input's size, as work counted on the handle
# (c3d__work_done, internal header): many subjects over many points.
# Parameter lookups hashed, and c3dtool diff's parameter pairing
# (tools/param_pairs.c, built in) sorted.
add_executable(test_time_bounds test_time_bounds.c ${PROJECT_SOURCE_DIR}/tools/param_pairs.c)
target_compile_options(test_time_bounds PRIVATE ${C3D_WARNINGS})
target_compile_definitions(test_time_bounds PRIVATE _POSIX_C_SOURCE=200809L)
target_include_directories(test_time_bounds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..
  ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(test_time_bounds PRIVATE c3d_static c3dgen m)
add_test(NAME test_time_bounds COMMAND test_time_bounds)
set_tests_properties(test_time_bounds PROPERTIES TIMEOUT 120 LABELS hostile)
if(Python3_Interpreter_FOUND)
  add_test(NAME hostile_values
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/valuestest.py
            $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample>
            ${CMAKE_CURRENT_BINARY_DIR}/values)
  set_tests_properties(hostile_values PROPERTIES TIMEOUT 300 LABELS hostile)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME hostile_escape
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/escapetest.py
            $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample>
            ${CMAKE_CURRENT_BINARY_DIR}/escape)
  set_tests_properties(hostile_escape PROPERTIES TIMEOUT 300 LABELS hostile)
endif()

# Values that make no sense diagnosed at open (rates, frame ranges) and
# event times beyond a float refused.
add_executable(test_values test_values.c)
target_compile_options(test_values PRIVATE ${C3D_WARNINGS})
target_compile_definitions(test_values PRIVATE _POSIX_C_SOURCE=200809L)
target_include_directories(test_values PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(test_values PRIVATE c3d_static c3dgen m)
add_test(NAME test_values COMMAND test_values)
set_tests_properties(test_values PROPERTIES TIMEOUT 120 LABELS hostile)
