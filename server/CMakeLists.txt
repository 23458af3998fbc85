# remesh::proto_convert — proto <-> core conversion (shared by the server and the client library).
add_library(remesh_proto_convert STATIC proto_convert.cc)
add_library(remesh::proto_convert ALIAS remesh_proto_convert)
target_include_directories(remesh_proto_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(remesh_proto_convert PUBLIC remesh::core remesh::proto PRIVATE remesh::warnings)

# remesh::server_lib — the service class, worker pool, status mapping, server wiring.
add_library(remesh_server_lib STATIC remesh_service.cc job_spec.cc job_exec.cc server.cc status.cc
            worker_pool.cc worker_process.cc)
add_library(remesh::server_lib ALIAS remesh_server_lib)
target_link_libraries(remesh_server_lib
  PUBLIC remesh::proto_convert remesh::proto gRPC::grpc++ gRPC::grpc++_reflection Threads::Threads
  PRIVATE remesh::warnings)
target_compile_definitions(remesh_server_lib PRIVATE REMESH_VERSION="${PROJECT_VERSION}")

# remesh-worker — runs one job in a process of its own for remesh-server (worker_process.h).
add_executable(remesh-worker worker_main.cc)
target_link_libraries(remesh-worker PRIVATE remesh::server_lib remesh::warnings)

# remesh-server — thin main (flags, signals); starts remesh-worker from its own directory.
add_executable(remesh-server main.cc)
target_link_libraries(remesh-server PRIVATE remesh::server_lib remesh::warnings)
add_dependencies(remesh-server remesh-worker)
