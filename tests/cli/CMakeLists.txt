# Tests of the c3dtool command line (added by tests/CMakeLists.txt).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "python3 not found: the c3dtool tests are not registered")
  return()
endif()

set(_cli_runner ${CMAKE_CURRENT_SOURCE_DIR}/clitest.py)
set(_cli_work ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME cli_golden
  COMMAND ${Python3_EXECUTABLE} ${_cli_runner} golden
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample>
          ${PROJECT_SOURCE_DIR}/tests/golden ${_cli_work}/golden)
add_test(NAME cli_errors
  COMMAND ${Python3_EXECUTABLE} ${_cli_runner} errors
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/errors)
add_test(NAME cli_usage
  COMMAND ${Python3_EXECUTABLE} ${_cli_runner} usage $<TARGET_FILE:c3dtool>)

# Every command over every real sample file; skipped (77) without them.
# C3D_SAMPLES in the environment overrides the configured directory.
if(DEFINED C3D_SAMPLES_DIR)
  set(_cli_samples ${C3D_SAMPLES_DIR})
else()
  set(_cli_samples ${PROJECT_SOURCE_DIR}/../shared/c3d-samples)
endif()
add_test(NAME cli_samples
  COMMAND ${Python3_EXECUTABLE} ${_cli_runner} samples
          $<TARGET_FILE:c3dtool> ${_cli_samples})

set_tests_properties(cli_golden cli_errors cli_usage PROPERTIES TIMEOUT 300)
set_tests_properties(cli_samples PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77)

# The editing commands (convert, set, cut, rename, events --add/--remove)
# on the example file, and on a few sample files (skipped without them).
set(_cli_edit ${CMAKE_CURRENT_SOURCE_DIR}/edittest.py)
foreach(_mode convert set cut rename events)
  add_test(NAME cli_edit_${_mode}
    COMMAND ${Python3_EXECUTABLE} ${_cli_edit} ${_mode}
            $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/edit)
  # Generous: the sanitizer build runs them several times slower.
  set_tests_properties(cli_edit_${_mode} PROPERTIES TIMEOUT 900)
endforeach()
add_test(NAME cli_edit_samples
  COMMAND ${Python3_EXECUTABLE} ${_cli_edit} samples
          $<TARGET_FILE:c3dtool> ${_cli_samples} ${_cli_work}/edit)
set_tests_properties(cli_edit_samples PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77)

# --- c3dtool forces and info's plate lines (owned by the force-platform work)
add_test(NAME cli_forces
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/forcestest.py synth
          $<TARGET_FILE:c3dtool> ${_cli_work}/forces)
add_test(NAME cli_forces_samples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/forcestest.py samples
          $<TARGET_FILE:c3dtool> ${_cli_samples})
set_tests_properties(cli_forces PROPERTIES TIMEOUT 600)
set_tests_properties(cli_forces_samples PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77)

# --- analog scaling commands (owned by the analog-integrity work) ----------
# analog --raw/--physical, scale, audit, convert --storage int on files the
# script writes itself; audit over a few samples (skipped without them).
add_test(NAME cli_analog
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/analogtest.py synth
          $<TARGET_FILE:c3dtool> ${_cli_work}/analog)
add_test(NAME cli_analog_samples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/analogtest.py samples
          $<TARGET_FILE:c3dtool> ${_cli_samples} ${_cli_work}/analog-samples)
set_tests_properties(cli_analog PROPERTIES TIMEOUT 300)
set_tests_properties(cli_analog_samples PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# --- synth, bench, info over many files with --jobs (owned by the
# performance work): valid and reproducible synth files, bench's exact key
# set in every mode (numbers never checked), --jobs keeping the order.
add_test(NAME cli_perf
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/perftest.py
          $<TARGET_FILE:c3dtool> ${_cli_work}/perf)
set_tests_properties(cli_perf PROPERTIES TIMEOUT 900)
if(C3D_SANITIZE)
  # memory bounds mean nothing under the sanitizers' shadow memory
  set_tests_properties(cli_perf PROPERTIES ENVIRONMENT "C3D_SANITIZED=1")
endif()

# --- c3dtool export, text formats (TRC, MOT/STO, CSV, JSON): read back and
# checked against the example's formulas and known plate loads; TRC and MOT
# of sample_10 against c3dtool points/forces (skipped without the samples).
add_test(NAME cli_export
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/exporttest.py synth
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample>
          ${PROJECT_SOURCE_DIR}/tests/golden ${_cli_work}/export)
add_test(NAME cli_export_samples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/exporttest.py samples
          $<TARGET_FILE:c3dtool> ${_cli_samples} ${_cli_work}/export-samples)
set_tests_properties(cli_export PROPERTIES TIMEOUT 600)
set_tests_properties(cli_export_samples PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# --- c3dtool plot (owned by the plot/help work): the SVG read back with an
# XML parser against the example's formulas, a long file written by the
# script (decimation, spikes, gaps), and --forces on force-plate samples.
add_test(NAME cli_plot
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plottest.py example
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/plot)
add_test(NAME cli_plot_decimate
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plottest.py decimate
          $<TARGET_FILE:c3dtool> ${_cli_work}/plot-long)
add_test(NAME cli_plot_samples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plottest.py samples
          $<TARGET_FILE:c3dtool> ${_cli_samples} ${_cli_work}/plot-samples)
set_tests_properties(cli_plot cli_plot_decimate PROPERTIES TIMEOUT 600)
set_tests_properties(cli_plot_samples PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# --- c3dtool rotations and info's rotation lines (owned by the ROTATION work):
# files with a ROTATION block written by the script, values checked against
# the float32 it stored, the long header pinned.
add_test(NAME cli_rotations
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/rotationstest.py
          $<TARGET_FILE:c3dtool> ${_cli_work}/rotations)
set_tests_properties(cli_rotations PROPERTIES TIMEOUT 300)

# --- export to .mat and diff (owned by the MAT + diff work) ----------------
# .mat read back with scipy (v5) and h5py (v7.3) from Debian's python3
# (mattest.py hands over to /usr/bin/python3 when this one lacks scipy);
# skipped (77) without libmatio or scipy, or without the samples.
add_test(NAME cli_mat
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mattest.py files
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/mat)
add_test(NAME cli_mat_samples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mattest.py samples
          $<TARGET_FILE:c3dtool> ${_cli_samples} ${_cli_work}/mat-samples)
set_tests_properties(cli_mat cli_mat_samples PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)

# --- c3dtool help, man pages, bash completion, progress bars (owned by the
# plot/help work)
set(_cli_help ${CMAKE_CURRENT_SOURCE_DIR}/helptest.py)
add_test(NAME cli_help
  COMMAND ${Python3_EXECUTABLE} ${_cli_help} help $<TARGET_FILE:c3dtool>)
add_test(NAME cli_man
  COMMAND ${Python3_EXECUTABLE} ${_cli_help} man $<TARGET_FILE:c3dtool>
          ${PROJECT_SOURCE_DIR}/man ${PROJECT_BINARY_DIR} ${CMAKE_COMMAND}
          ${_cli_work}/man-install)
add_test(NAME cli_completion
  COMMAND ${Python3_EXECUTABLE} ${_cli_help} completion $<TARGET_FILE:c3dtool>
          ${PROJECT_SOURCE_DIR}/completion/c3dtool.bash ${_cli_work}/completion)
add_test(NAME cli_progress
  COMMAND ${Python3_EXECUTABLE} ${_cli_help} progress $<TARGET_FILE:c3dtool>
          ${_cli_work}/progress)
set_tests_properties(cli_help cli_man cli_completion cli_progress PROPERTIES
  TIMEOUT 600 SKIP_RETURN_CODE 77)

# --- points --kind/--subject/--strip-prefix and info's kind and subject
# lines (owned by the point-kinds work): files made with rename and set
# from the example; sample_09 and sample_04 (skipped, 77, without them).
add_test(NAME cli_kinds
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kindstest.py synth
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/kinds)
add_test(NAME cli_kinds_samples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kindstest.py samples
          $<TARGET_FILE:c3dtool> ${_cli_samples})
set_tests_properties(cli_kinds PROPERTIES TIMEOUT 300)
set_tests_properties(cli_kinds_samples PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
add_test(NAME cli_diff
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/difftest.py files
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/diff)
add_test(NAME cli_diff_samples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/difftest.py samples
          $<TARGET_FILE:c3dtool> ${_cli_samples} ${_cli_work}/diff-samples)
set_tests_properties(cli_diff cli_diff_samples PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# --- c3dtool index / query (the catalogue): generated trials checked table
# by table against info/events/points, re-indexing after touching, editing,
# corrupting and deleting files, a reader in a second process; the sample
# folder (skipped without it).  Only when c3dtool has SQLite.
if(C3D_HAVE_SQLITE)
  add_test(NAME cli_index
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/indextest.py files
            $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/index)
  add_test(NAME cli_index_samples
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/indextest.py samples
            $<TARGET_FILE:c3dtool> ${_cli_samples} ${_cli_work}/index-samples)
  set_tests_properties(cli_index cli_index_samples PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
else()
  add_test(NAME cli_index
    COMMAND ${Python3_EXECUTABLE} -c "print('SKIP: c3dtool built without SQLite (apt-get install libsqlite3-dev)'); raise SystemExit(77)")
  set_tests_properties(cli_index PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The catalogue's SHA-256 (tools/sha256.c) against the FIPS 180-4 digests.
add_executable(test_sha256 test_sha256.c ${PROJECT_SOURCE_DIR}/tools/sha256.c)
target_include_directories(test_sha256 PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_compile_options(test_sha256 PRIVATE ${C3D_WARNINGS})
add_test(NAME test_sha256 COMMAND test_sha256)

# --- c3dtool fill and filter (processing): the summary contract, valid
# frames unchanged, gaps filled, errors (docs/processing.md)
add_test(NAME cli_process
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/processtest.py
          $<TARGET_FILE:c3dtool> ${_cli_work}/process)
set_tests_properties(cli_process PROPERTIES TIMEOUT 300)

# --- c3dtool events detect (gait events from forces and markers)
add_test(NAME cli_gait
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gaittest.py files
          $<TARGET_FILE:c3dtool> ${_cli_work}/gait)
add_test(NAME cli_gait_samples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gaittest.py samples
          $<TARGET_FILE:c3dtool> ${_cli_samples})
set_tests_properties(cli_gait cli_gait_samples PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)

# --- trust on real trials (issue 14): the warning line of a repaired file,
# --no-warnings, --strict on every reading command, NaN points invalid.
add_test(NAME cli_trust
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/trusttest.py warnings
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/trust)
set_tests_properties(cli_trust PROPERTIES TIMEOUT 600)
# empty selections and unknown names: errors with reasons, no offset
add_test(NAME cli_trust_errors
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/trusttest.py errors
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/trust-errors)
set_tests_properties(cli_trust_errors PROPERTIES TIMEOUT 600
  ENVIRONMENT "C3D_HAVE_RSVG=${C3D_HAVE_RSVG};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-fontconfig.supp:print_suppressions=0")
# one time base in every output (capture time by default, --time trial)
add_test(NAME cli_trust_time
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/trusttest.py time
          $<TARGET_FILE:c3dtool> $<TARGET_FILE:mkexample> ${_cli_work}/trust-time)
set_tests_properties(cli_trust_time PROPERTIES TIMEOUT 600)

# Under the sanitizers the sample sweeps take every 6th sample file
# (cliutil.sample_files) and the encoding sweeps three of the six
# encodings (clitest.ENCODINGS, C3D_QUICK): test_samples and the corpus
# tests still walk every file through the library there, and the native
# run sweeps everything.
if(C3D_SANITIZE)
  get_property(_cli_tests DIRECTORY PROPERTY TESTS)
  set_property(TEST ${_cli_tests} APPEND PROPERTY ENVIRONMENT "C3D_SAMPLE_STRIDE=6;C3D_QUICK=1")
endif()
