# The MATLAB / GNU Octave binding: build/matlab/ holds c3dread.mex,
# c3dforces.mex and c3dwrite.mex (built with Octave's mkoctfile --mex,
# the static library linked in, so nothing else needs to be found at run
# time) and the .m files that carry their help text.  Use it with
# addpath('build/matlab').  MATLAB builds the same sources with
# matlab/build_mex.m.  Added by the top-level CMakeLists.txt; `make octave`
# builds the target `octave` alone.

# Found again at every configure, so that Octave installed or removed
# since the last one is noticed (tools/configure.sh re-runs CMake then).
unset(C3D_MKOCTFILE CACHE)
unset(C3D_OCTAVE_CLI CACHE)
find_program(C3D_MKOCTFILE mkoctfile)
find_program(C3D_OCTAVE_CLI octave-cli)

set(C3D_MEX_OUT ${CMAKE_BINARY_DIR}/matlab)
set(_mex_functions c3dread c3dforces c3dwrite)
set(_mex_common c3dmex c3dmex_read c3dmex_build)
set(_mex_help c3dread.m c3dforces.m c3dwrite.m)

set(_mex_why "")
if(NOT C3D_MKOCTFILE)
  set(_mex_why "mkoctfile not found (apt-get install liboctave-dev)")
elseif(C3D_SANITIZE OR CMAKE_C_FLAGS MATCHES "-fsanitize")
  # an instrumented libc3d.a cannot be loaded into an uninstrumented Octave
  set(_mex_why "not built with C3D_SANITIZE (Octave itself is not instrumented)")
endif()

if(_mex_why STREQUAL "")
  # The project's warnings (and -Werror under C3D_WERROR) for our sources;
  # mkoctfile takes the compiler flags from CFLAGS.
  string(REPLACE ";" " " _mex_cflags "-std=c11 -O2 -g ${C3D_WARNINGS} -D_POSIX_C_SOURCE=200809L -DC3DMEX_OCTAVE")
  set(_mex_objects "")
  foreach(src ${_mex_functions} ${_mex_common})
    set(_obj ${C3D_MEX_OUT}/obj/${src}.o)
    add_custom_command(OUTPUT ${_obj}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${C3D_MEX_OUT}/obj
      COMMAND ${CMAKE_COMMAND} -E env "CFLAGS=${_mex_cflags}"
              ${C3D_MKOCTFILE} --mex -c -I${PROJECT_SOURCE_DIR}/include
              ${CMAKE_CURRENT_SOURCE_DIR}/${src}.c -o ${_obj}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}.c ${CMAKE_CURRENT_SOURCE_DIR}/c3dmex.h
              ${PROJECT_SOURCE_DIR}/include/c3d.h
      COMMENT "mkoctfile: matlab/${src}.c"
      VERBATIM)
    set(_mex_obj_${src} ${_obj})
  endforeach()
  set(_common_objs "")
  foreach(src ${_mex_common})
    list(APPEND _common_objs ${_mex_obj_${src}})
  endforeach()
  set(_mex_outputs "")
  foreach(fn ${_mex_functions})
    add_custom_command(OUTPUT ${C3D_MEX_OUT}/${fn}.mex
      COMMAND ${C3D_MKOCTFILE} --mex -o ${C3D_MEX_OUT}/${fn}.mex
              ${_mex_obj_${fn}} ${_common_objs} $<TARGET_FILE:c3d_static> -lpthread -lm
      DEPENDS ${_mex_obj_${fn}} ${_common_objs} c3d_static
      COMMENT "mkoctfile: build/matlab/${fn}.mex"
      VERBATIM)
    list(APPEND _mex_outputs ${C3D_MEX_OUT}/${fn}.mex)
  endforeach()
  foreach(m ${_mex_help})
    add_custom_command(OUTPUT ${C3D_MEX_OUT}/${m}
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${m} ${C3D_MEX_OUT}/${m}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${m}
      VERBATIM)
    list(APPEND _mex_outputs ${C3D_MEX_OUT}/${m})
  endforeach()
  add_custom_target(octave ALL DEPENDS ${_mex_outputs})
  message(STATUS "MATLAB/Octave binding: build/matlab (mkoctfile ${C3D_MKOCTFILE})")
else()
  add_custom_target(octave
    COMMAND ${CMAKE_COMMAND} -E echo "octave: ${_mex_why}"
    COMMAND ${CMAKE_COMMAND} -E false)
  message(STATUS "MATLAB/Octave binding not built: ${_mex_why}")
endif()

if(C3D_BUILD_TESTS)
  # matlab/tests/run_tests.m: the values against c3dtool's output on the
  # sample files, the round trip through c3dwrite, the error identifiers.
  # SKIP (77) without Octave or without the sample files.
  if(_mex_why STREQUAL "" AND C3D_OCTAVE_CLI)
    add_test(NAME octave_binding
      COMMAND ${C3D_OCTAVE_CLI} --no-gui --no-window-system --norc --quiet
              ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_tests.m)
    set_tests_properties(octave_binding PROPERTIES
      SKIP_RETURN_CODE 77 TIMEOUT 900
      ENVIRONMENT "C3D_MEX_DIR=${C3D_MEX_OUT};C3DTOOL=$<TARGET_FILE:c3dtool>;C3D_SAMPLES_DEFAULT=${C3D_SAMPLES_DIR};C3D_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}/work")
  else()
    if(NOT C3D_OCTAVE_CLI)
      set(_mex_why "octave-cli not found (apt-get install octave)")
    endif()
    add_test(NAME octave_binding
      COMMAND sh -c "echo 'SKIP: ${_mex_why}'; exit 77")
    set_tests_properties(octave_binding PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()
