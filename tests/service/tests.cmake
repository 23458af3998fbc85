# Service tests: an in-process remesh-server on 127.0.0.1:0 driven by the real client library.
if(REMESH_BUILD_SERVICE)
  remesh_add_test(service_test
    ${CMAKE_CURRENT_LIST_DIR}/service_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/proto_convert_test.cpp)
  target_link_libraries(service_test PRIVATE remesh::server_lib remesh::client)
endif()
