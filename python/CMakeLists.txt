# The Python binding: build/python/libc3d/ holds the package (the .py files
# copied from python/libc3d/) and the extension _libc3d, linked with the
# static library.  Use it with PYTHONPATH=build/python.  Added by the
# top-level CMakeLists.txt when C3D_PYTHON_BUILD is ON (python/detect.cmake).

set(C3D_PY_OUT ${CMAKE_BINARY_DIR}/python)

Python3_add_library(_libc3d MODULE WITH_SOABI
  src/_libc3d.c src/file.c src/params.c src/edit.c src/save.c src/pool.c src/process.c)
# Python's and numpy's headers come from imported targets, so they are
# system includes: the warnings below apply to our own code only.
target_link_libraries(_libc3d PRIVATE c3d_static Python3::NumPy)
target_compile_options(_libc3d PRIVATE ${C3D_WARNINGS})
set_target_properties(_libc3d PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${C3D_PY_OUT}/libc3d
  C_VISIBILITY_PRESET hidden)

set(C3D_PY_FILES __init__.py _frames.py dask.py _catalogue.py)
set(_c3d_py_outputs "")
foreach(f ${C3D_PY_FILES})
  add_custom_command(OUTPUT ${C3D_PY_OUT}/libc3d/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            ${CMAKE_CURRENT_SOURCE_DIR}/libc3d/${f} ${C3D_PY_OUT}/libc3d/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/libc3d/${f}
    COMMENT "Copying python/libc3d/${f}")
  list(APPEND _c3d_py_outputs ${C3D_PY_OUT}/libc3d/${f})
endforeach()
add_custom_target(libc3d_python ALL DEPENDS ${_c3d_py_outputs})
add_dependencies(_libc3d libc3d_python)

if(C3D_BUILD_TESTS)
  # python/tests/run_pytest.py runs `python3 -m pytest python/tests -q`;
  # it reports SKIP (77) when pytest is missing or no test was collected.
  add_test(NAME python_binding
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py)
  set_tests_properties(python_binding PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${C3D_PY_OUT};C3DTOOL=$<TARGET_FILE:c3dtool>;MKEXAMPLE=$<TARGET_FILE:mkexample>;C3D_SAMPLES_DEFAULT=${C3D_SAMPLES_DIR}")
endif()

# make install / make deb: the package (the .py files and the extension)
# into C3D_PYTHON_INSTALL_DIR under the prefix.  Default: Debian's own
# folder for the prefix /usr (lib/python3/dist-packages), else the
# interpreter's version folder (dist-packages where its sys.path has such
# folders, as Debian's has for /usr/local; site-packages elsewhere): with
# another prefix, PYTHONPATH names the folder.
if(NOT DEFINED C3D_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
    "import sys; print('dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages')"
    OUTPUT_VARIABLE _c3d_py_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr" AND _c3d_py_site STREQUAL "dist-packages")
    set(_c3d_py_dir lib/python3/dist-packages)
  else()
    set(_c3d_py_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_c3d_py_site})
  endif()
  set(C3D_PYTHON_INSTALL_DIR ${_c3d_py_dir} CACHE STRING
      "Where make install puts the Python package (relative: under the prefix)")
endif()
install(TARGETS _libc3d LIBRARY DESTINATION ${C3D_PYTHON_INSTALL_DIR}/libc3d COMPONENT python)
foreach(f ${C3D_PY_FILES})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/libc3d/${f}
          DESTINATION ${C3D_PYTHON_INSTALL_DIR}/libc3d COMPONENT python)
endforeach()
