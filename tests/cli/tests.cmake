# CLI tests: run the built binaries (remesh-client; remesh-server when the service is built).
add_test(NAME cli_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/cli_test.sh
          $<TARGET_FILE_DIR:remesh-client> ${CMAKE_CURRENT_BINARY_DIR}/cli_test_work
          $<BOOL:${REMESH_BUILD_SERVICE}>)
set_tests_properties(cli_test PROPERTIES TIMEOUT 120 LABELS "cli")
