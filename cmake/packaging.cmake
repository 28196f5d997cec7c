# make deb: Debian packages of the install components (CPack's DEB
# generator), one package each:
#   libc3d1        lib     the shared library
#   libc3d-dev     dev     header, static library, pkg-config and CMake files
#   c3dtool        tools   the command-line tool, man pages, bash completion
#   python3-libc3d python  the Python binding (when it is built)
# The Makefile configures a build of its own with the prefix /usr for them.
set(CPACK_PACKAGE_NAME libc3d)
set(CPACK_PACKAGE_VENDOR "libc3d")
set(CPACK_PACKAGE_CONTACT "libc3d developers <libc3d@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Read and write C3D motion-capture files exactly")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# the run-time libraries each package links with (libc6, libmatio, ...)
# from dpkg-shlibdeps
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)

set(_c3d_so_major ${PROJECT_VERSION_MAJOR}) # the SOVERSION (src/CMakeLists.txt)
set(CPACK_DEBIAN_LIB_PACKAGE_NAME libc3d${_c3d_so_major})
set(CPACK_DEBIAN_LIB_PACKAGE_SECTION libs)
set(CPACK_COMPONENT_LIB_DESCRIPTION "C3D motion-capture files: the shared library")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libc3d-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_DEV_DESCRIPTION "C3D motion-capture files: header, static library, pkg-config and CMake files")
set(CPACK_COMPONENT_DEV_DEPENDS lib)
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME c3dtool)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION science)
set(CPACK_COMPONENT_TOOLS_DESCRIPTION "C3D motion-capture files: the c3dtool command")
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-libc3d)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3, python3-numpy")
set(CPACK_COMPONENT_PYTHON_DESCRIPTION "C3D motion-capture files: the Python binding")
set(CPACK_COMPONENTS_ALL lib dev tools)
if(C3D_PYTHON_BUILD)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/packages)
include(CPack)
