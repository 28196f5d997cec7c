# c3dtool: the command-line interface, a thin layer over include/c3d.h.
add_executable(c3dtool
  c3dtool.c cli_common.c format.c
  cmd_info.c cmd_params.c cmd_points.c cmd_analog.c cmd_events.c
  cmd_forces.c cli_plates.c
  cmd_convert.c cmd_set.c cmd_cut.c cmd_rename.c
  cmd_scale.c cmd_audit.c cmd_diff.c param_pairs.c
  cmd_synth.c cmd_bench.c cli_jobs.c progress.c cmd_plot.c plot_png.c svg.c
  cmd_export.c export_text.c export_trc.c export_mot.c export_csv.c
  export_json.c export_mat.c cmd_rotations.c cli_output.c cli_edit.c
  cmd_fill.c cmd_filter.c cmd_events_detect.c cmd_view.c)
# c3dtool view takes the viewer page (make viewer: BUILD/viewer/index.html)
# from the build tree, else from the installed share folder
include(GNUInstallDirs)
target_compile_definitions(c3dtool PRIVATE
  C3D_VIEWER_BUILD_DIR="${PROJECT_BINARY_DIR}/viewer"
  C3D_VIEWER_SHARE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/libc3d/viewer")
find_package(Threads REQUIRED)
target_link_libraries(c3dtool PRIVATE c3d_static m Threads::Threads)
target_compile_options(c3dtool PRIVATE ${C3D_WARNINGS})

# .mat export (export_mat.c) through libmatio when pkg-config finds it;
# without it c3dtool still builds and export to .mat reports the error.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(MATIO IMPORTED_TARGET matio)
endif()
if(MATIO_FOUND)
  target_compile_definitions(c3dtool PRIVATE HAVE_MATIO=1)
  target_link_libraries(c3dtool PRIVATE PkgConfig::MATIO)
  set(C3D_HAVE_MATIO ON CACHE INTERNAL "c3dtool writes .mat files")
else()
  message(STATUS "libmatio not found: c3dtool export cannot write .mat files")
  set(C3D_HAVE_MATIO OFF CACHE INTERNAL "c3dtool writes .mat files")
endif()
# index and query (the catalogue) through SQLite when pkg-config finds it;
# without it both commands say how to get them.
if(PKG_CONFIG_FOUND)
  pkg_check_modules(SQLITE3 IMPORTED_TARGET sqlite3)
endif()
if(SQLITE3_FOUND)
  target_sources(c3dtool PRIVATE catalogue.c cmd_index.c cmd_query.c sha256.c)
  target_link_libraries(c3dtool PRIVATE PkgConfig::SQLITE3)
  set(C3D_HAVE_SQLITE ON CACHE INTERNAL "c3dtool index and query")
else()
  message(STATUS "SQLite not found: c3dtool index and query are not available")
  target_sources(c3dtool PRIVATE cmd_nocatalogue.c)
  set(C3D_HAVE_SQLITE OFF CACHE INTERNAL "c3dtool index and query")
endif()
# plot -o OUT.png (plot_png.c) renders the SVG through librsvg and cairo
# when pkg-config finds them; without them plot refuses .png with a clear
# message (SVG output is unchanged).
option(C3D_WITH_RSVG "plot -o OUT.png through librsvg when it is found" ON)
if(PKG_CONFIG_FOUND AND C3D_WITH_RSVG)
  pkg_check_modules(RSVG IMPORTED_TARGET librsvg-2.0 cairo)
endif()
if(RSVG_FOUND)
  target_compile_definitions(c3dtool PRIVATE HAVE_RSVG=1)
  target_link_libraries(c3dtool PRIVATE PkgConfig::RSVG)
  set(C3D_HAVE_RSVG ON CACHE INTERNAL "c3dtool plot writes PNG")
else()
  message(STATUS "librsvg/cairo not found: c3dtool plot cannot write .png files")
  set(C3D_HAVE_RSVG OFF CACHE INTERNAL "c3dtool plot writes PNG")
endif()
set_target_properties(c3dtool PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

include(GNUInstallDirs)
install(TARGETS c3dtool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
install(FILES ${PROJECT_SOURCE_DIR}/man/c3dtool.1
  DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tools)
# One page per command (man/mkman.py writes them from the help texts) and
# the bash completion.
file(GLOB _c3dtool_command_pages ${PROJECT_SOURCE_DIR}/man/c3dtool-*.1)
install(FILES ${_c3dtool_command_pages}
  DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tools)
install(FILES ${PROJECT_SOURCE_DIR}/completion/c3dtool.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME c3dtool COMPONENT tools)
# the viewer page of c3dtool view, when make viewer built it
install(FILES ${PROJECT_BINARY_DIR}/viewer/index.html
  DESTINATION ${CMAKE_INSTALL_DATADIR}/libc3d/viewer COMPONENT tools OPTIONAL)

# The CLI's tests are in tests/cli/CMakeLists.txt (added by tests/).
