# CLI helpers without gRPC (run, metrics, progress, output targets).
add_library(remesh_cli_support STATIC cli_support.cc)
target_include_directories(remesh_cli_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(remesh_cli_support PUBLIC remesh::core PRIVATE remesh::warnings)

# remesh-client: `run`, `generate` and `options` in-process, without gRPC (its libraries cost
# a small job's start-up 21 ms against 8); `submit`, `batch`, `health` and `info` are handed to
# remesh-client-service, the same CLI built with the service, beside it.
add_executable(remesh-client main.cc)
target_link_libraries(remesh-client PRIVATE remesh_cli_support remesh::core remesh::warnings)

if(REMESH_BUILD_SERVICE)
  # remesh::client — the client library (mesh bytes + JobOptions in, result + metrics out).
  add_library(remesh_client_lib STATIC remesh_client.cc batch.cc)
  add_library(remesh::client ALIAS remesh_client_lib)
  target_include_directories(remesh_client_lib PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(remesh_client_lib
    PUBLIC remesh::core
    PRIVATE remesh_cli_support remesh::proto_convert remesh::proto gRPC::grpc++
            nlohmann_json::nlohmann_json remesh::warnings)
  add_executable(remesh-client-service main.cc)
  target_link_libraries(remesh-client-service
    PRIVATE remesh_cli_support remesh::core remesh::client remesh::warnings)
  target_compile_definitions(remesh-client-service PRIVATE REMESH_WITH_SERVICE=1)
  target_compile_definitions(remesh-client PRIVATE REMESH_WITH_SERVICE=0 REMESH_SERVICE_BESIDE=1)
  add_dependencies(remesh-client remesh-client-service)
else()
  target_compile_definitions(remesh-client PRIVATE REMESH_WITH_SERVICE=0 REMESH_SERVICE_BESIDE=0)
endif()
