# Reliability tests against the real remesh-server binary (hostile inputs through the service,
# auth/TLS refusals, client and server faults). reliability_peer is a misbehaving raw-gRPC
# client the fault tests start and kill.
if(REMESH_BUILD_SERVICE)
  add_executable(reliability_peer ${CMAKE_CURRENT_LIST_DIR}/reliability_peer.cpp)
  target_link_libraries(reliability_peer PRIVATE remesh::proto gRPC::grpc++ remesh::warnings)
  target_include_directories(reliability_peer PRIVATE ${PROJECT_SOURCE_DIR})

  remesh_add_test(reliability_test ${CMAKE_CURRENT_LIST_DIR}/reliability_test.cpp
                  ${CMAKE_CURRENT_LIST_DIR}/reliability_faults_test.cpp
                  ${CMAKE_CURRENT_LIST_DIR}/isolation_test.cpp)
  target_link_libraries(reliability_test PRIVATE remesh::client remesh::proto gRPC::grpc++)
  target_compile_definitions(reliability_test PRIVATE
    REMESH_SERVER_BIN="$<TARGET_FILE:remesh-server>"
    REMESH_CLIENT_BIN="$<TARGET_FILE:remesh-client>"
    REMESH_PEER_BIN="$<TARGET_FILE:reliability_peer>")
  add_dependencies(reliability_test remesh-server remesh-worker remesh-client reliability_peer)
endif()
