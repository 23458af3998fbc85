# CLI tests: run the built binaries (remesh-client; remesh-server when the service is built).
add_test(NAME cli_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/cli_test.sh
          $<TARGET_FILE_DIR:remesh-client> ${CMAKE_CURRENT_BINARY_DIR}/cli_test_work
          $<BOOL:${REMESH_BUILD_SERVICE}>)
set_tests_properties(cli_test PROPERTIES TIMEOUT 120 LABELS "cli")
# remesh-client batch over three local servers, one killed and one drained mid-batch.
if(REMESH_BUILD_SERVICE)
  add_test(NAME cli_batch_test
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/batch_test.sh
            $<TARGET_FILE_DIR:remesh-client> ${CMAKE_CURRENT_BINARY_DIR}/batch_test_work
            ${PROJECT_SOURCE_DIR}/tests/data)
  set_tests_properties(cli_batch_test PROPERTIES TIMEOUT 240 LABELS "cli;service")
endif()
# The job options' table: docs/OPTIONS.md current, every option a flag, ranges enforced.
add_test(NAME cli_options_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/options_test.sh
          $<TARGET_FILE_DIR:remesh-client> ${CMAKE_CURRENT_BINARY_DIR}/options_test_work
          ${PROJECT_SOURCE_DIR}/docs/OPTIONS.md)
set_tests_properties(cli_options_test PROPERTIES TIMEOUT 120 LABELS "cli")
# Per-vertex colours of a file made by another tool through run (and submit), checked by Draco.
add_test(NAME cli_attributes_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/attributes_test.sh
          $<TARGET_FILE_DIR:remesh-client> ${CMAKE_CURRENT_BINARY_DIR}/attributes_test_work
          ${PROJECT_SOURCE_DIR}/tests/data $<BOOL:${REMESH_BUILD_SERVICE}>)
set_tests_properties(cli_attributes_test PROPERTIES TIMEOUT 120 LABELS "cli")
