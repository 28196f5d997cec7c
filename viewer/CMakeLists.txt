# The viewer's tests (make viewer builds what they test: BUILD/viewer).
# Each skips with a SKIP line when node, the built viewer, chromium or the
# sample files are absent.
if(DEFINED C3D_SAMPLES_DIR)
  set(_viewer_samples ${C3D_SAMPLES_DIR})
else()
  set(_viewer_samples ${PROJECT_SOURCE_DIR}/../shared/c3d-samples)
endif()
set(_viewer_run ${CMAKE_CURRENT_SOURCE_DIR}/test/run.sh)
set(_viewer_built ${PROJECT_BINARY_DIR}/viewer)
# the JS library against c3dtool on every sample file
add_test(NAME viewer_js_api
  COMMAND sh ${_viewer_run} api $<TARGET_FILE:c3dtool> ${_viewer_samples} ${_viewer_built})
# c3dtool view's page in headless Chromium
add_test(NAME viewer_page
  COMMAND sh ${_viewer_run} page $<TARGET_FILE:c3dtool> ${_viewer_samples} ${_viewer_built})
set_tests_properties(viewer_js_api viewer_page PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
