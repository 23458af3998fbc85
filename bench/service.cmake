# Service throughput: an in-process server on 127.0.0.1:0 driven by the client library.
if(REMESH_BUILD_SERVICE)
  remesh_add_bench(service_bench ${CMAKE_CURRENT_LIST_DIR}/service_bench.cpp)
  target_link_libraries(service_bench PRIVATE remesh::server_lib remesh::client)
endif()

# Service overhead: submit - run for a 1M-vertex job (OBJ and Draco), loopback throughput.
if(REMESH_BUILD_SERVICE)
  remesh_add_bench(service_overhead_bench ${CMAKE_CURRENT_LIST_DIR}/service_overhead_bench.cpp)
  target_link_libraries(service_overhead_bench PRIVATE remesh::server_lib remesh::client)
  target_compile_definitions(service_overhead_bench PRIVATE
    REMESH_WORKER_BIN="$<TARGET_FILE:remesh-worker>")
  add_dependencies(service_overhead_bench remesh-worker)
endif()
