# Service tests: an in-process remesh-server on 127.0.0.1:0 driven by the real client library.
if(REMESH_BUILD_SERVICE)
  remesh_add_test(service_test
    ${CMAKE_CURRENT_LIST_DIR}/service_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/service_scheduling_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/proto_convert_test.cpp)
  target_link_libraries(service_test PRIVATE remesh::server_lib remesh::client)
endif()

# An independent Python client (grpcio, code generated from the proto by grpc_tools) against
# the remesh-server binary; skipped when python3 lacks the grpc / grpc_tools modules.
if(REMESH_BUILD_SERVICE)
  add_test(NAME service_python_client
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/python_client_test.sh
            $<TARGET_FILE_DIR:remesh-server> ${CMAKE_CURRENT_BINARY_DIR}/service_python_client_work
            ${CMAKE_CURRENT_LIST_DIR}/python_client.py)
  set_tests_properties(service_python_client PROPERTIES
    TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "service")
endif()
