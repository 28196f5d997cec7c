# The example programs of docs/API.md, one per task.  Each is built with the
# project's warnings and run by ctest on the example file (tests/support/
# EXAMPLE.md, written here by mkexample) or on a file it creates itself; each
# checks its results and exits non-zero when one is wrong.
set(C3D_EXAMPLES open params read_points kinds rotations read_analog events
    scale edit save forces process stream errors numbers)
set(_example_file ${CMAKE_CURRENT_BINARY_DIR}/example.c3d)
set(_example_out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${_example_out})

add_test(NAME example_file COMMAND mkexample ${_example_file})
set_tests_properties(example_file PROPERTIES FIXTURES_SETUP c3d_example_file)

foreach(_ex ${C3D_EXAMPLES})
  add_executable(example_${_ex} ${_ex}.c)
  target_compile_options(example_${_ex} PRIVATE ${C3D_WARNINGS})
  target_link_libraries(example_${_ex} PRIVATE c3d_static m)
  add_test(NAME example_${_ex}
    COMMAND example_${_ex} ${_example_file} ${_example_out}/${_ex}.c3d)
  set_tests_properties(example_${_ex} PROPERTIES
    FIXTURES_REQUIRED c3d_example_file TIMEOUT 300)
endforeach()

# docs/API.md names every function of include/c3d.h and holds every
# example above verbatim.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME api_doc_coverage
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_api_doc.py
            ${PROJECT_SOURCE_DIR}/include/c3d.h ${PROJECT_SOURCE_DIR}/docs/API.md
            ${CMAKE_CURRENT_SOURCE_DIR})
else()
  message(STATUS "python3 not found: api_doc_coverage is not registered")
endif()
