cmake_minimum_required(VERSION 3.16)
project(libc3d VERSION 1.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

option(C3D_WERROR "Treat warnings as errors" OFF)
set(C3D_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

# Option structs (c3d_open_options, ...) grow by fields appended at the end;
# an initializer that names the leading fields zeroes the rest (C11 6.7.9),
# so -Wextra's missing-field-initializers warning is off.
set(C3D_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wvla -Wno-missing-field-initializers)
if(C3D_WERROR)
  list(APPEND C3D_WARNINGS -Werror)
endif()
if(C3D_SANITIZE)
  add_compile_options(-fsanitize=${C3D_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${C3D_SANITIZE})
endif()

add_subdirectory(src)     # the library: c3d_static, c3d_shared
add_subdirectory(tools)   # c3dtool
option(C3D_BUILD_BENCH "Build the bench/ programs (make bench runs them)" ON)
if(C3D_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------
option(C3D_BUILD_TESTS "Build the unit tests and register them with ctest" ON)

# Real sample files are read in place (never copied into the repo).  CI clones
# the repo with shared/ beside it; the environment variable C3D_SAMPLES
# overrides the default at configure time and again when a test runs.
if(DEFINED ENV{C3D_SAMPLES})
  set(_c3d_samples_default "$ENV{C3D_SAMPLES}")
else()
  set(_c3d_samples_default "${PROJECT_SOURCE_DIR}/../shared/c3d-samples")
endif()
set(C3D_SAMPLES_DIR "${_c3d_samples_default}" CACHE PATH "Directory of the c3d.org sample files")

# Python binding: option C3D_PYTHON, ON when Python 3 with its headers and
# numpy is found (python/detect.cmake); decided before the tests, which use
# the same interpreter.
include(python/detect.cmake)

if(C3D_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)    # fuzz targets, replayed over tests/regressions
  add_subdirectory(examples) # the programs of docs/API.md, built and run
  add_subdirectory(viewer)  # the browser viewer's tests (make viewer builds it)
endif()

# Python binding (python/ -> build/python), detected above.
if(C3D_PYTHON_BUILD)
  add_subdirectory(python)
endif()

# MATLAB / GNU Octave binding (matlab/ -> build/matlab), when mkoctfile is there.
add_subdirectory(matlab)

# ---------------------------------------------------------------------------
# Install: header, both libraries, pkg-config file, CMake package
# ---------------------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# find_package(libc3d) users link libc3d::c3d (shared) or libc3d::c3d_static.
set_target_properties(c3d_shared PROPERTIES EXPORT_NAME c3d)
set_target_properties(c3d_static PROPERTIES EXPORT_NAME c3d_static)

# Components (one Debian package each, cmake/packaging.cmake): lib (the
# shared library), dev (header, static library, pkg-config and CMake files),
# tools (c3dtool, its man pages and completion), python (the binding).
install(FILES include/c3d.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(TARGETS c3d_static c3d_shared EXPORT libc3dTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT lib NAMELINK_COMPONENT dev
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT lib)
# c3dtool (and its man page) are installed by tools/CMakeLists.txt.

set(C3D_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/libc3d)
install(EXPORT libc3dTargets NAMESPACE libc3d:: DESTINATION ${C3D_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(cmake/libc3dConfig.cmake.in
  ${PROJECT_BINARY_DIR}/libc3dConfig.cmake INSTALL_DESTINATION ${C3D_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/libc3dConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/libc3dConfig.cmake
              ${PROJECT_BINARY_DIR}/libc3dConfigVersion.cmake
        DESTINATION ${C3D_CMAKE_DIR} COMPONENT dev)

# pkg-config: written at install time so that `cmake --install --prefix P`
# (what `make install PREFIX=P` runs) records P, not the configure-time prefix.
# Outside the linker's own directories the flags carry an rpath, so that a
# program built with them runs without LD_LIBRARY_PATH.
foreach(_d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${_d}}")
    set(C3D_PC_${_d} "${CMAKE_INSTALL_${_d}}")
  else()
    set(C3D_PC_${_d} "\${prefix}/${CMAKE_INSTALL_${_d}}")
  endif()
endforeach()
install(CODE "
  set(C3D_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  set(C3D_PC_LIBDIR [[${C3D_PC_LIBDIR}]])
  set(C3D_PC_RPATH \"\")
  set(_c3d_system_libdirs [[${CMAKE_C_IMPLICIT_LINK_DIRECTORIES}]])
  set(_abs_libdir [[${CMAKE_INSTALL_LIBDIR}]])
  if(NOT IS_ABSOLUTE \"\${_abs_libdir}\")
    set(_abs_libdir \"\${CMAKE_INSTALL_PREFIX}/\${_abs_libdir}\")
  endif()
  list(FIND _c3d_system_libdirs \"\${_abs_libdir}\" _c3d_found)
  if(_c3d_found LESS 0)
    set(C3D_PC_RPATH \" -Wl,-rpath,\\\${libdir}\")
  endif()
  set(C3D_PC_INCLUDEDIR [[${C3D_PC_INCLUDEDIR}]])
  set(PROJECT_VERSION ${PROJECT_VERSION})
  configure_file([[${PROJECT_SOURCE_DIR}/libc3d.pc.in]] [[${PROJECT_BINARY_DIR}/libc3d.pc]] @ONLY)
" COMPONENT dev)
install(FILES ${PROJECT_BINARY_DIR}/libc3d.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT dev)

include(cmake/packaging.cmake)  # make deb
