# remesh::proto — generated C++ for proto/remesh/v1/remesh.proto plus the standard
# grpc.health.v1 protos (from Debian's grpc-proto, used by the CLI's `health`).
# Explicit protoc custom commands (docs/SERVICE-NOTES.md §2.1).
set(REMESH_PROTO_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${REMESH_PROTO_GEN})

function(remesh_grpc_proto out_var root file)   # root = the proto's import root
  file(RELATIVE_PATH rel ${root} ${file})
  string(REGEX REPLACE "\\.proto$" "" base ${rel})
  set(o ${REMESH_PROTO_GEN}/${base}.pb.cc ${REMESH_PROTO_GEN}/${base}.pb.h
        ${REMESH_PROTO_GEN}/${base}.grpc.pb.cc ${REMESH_PROTO_GEN}/${base}.grpc.pb.h)
  add_custom_command(OUTPUT ${o}
    COMMAND protobuf::protoc --proto_path=${root} --cpp_out=${REMESH_PROTO_GEN}
            --grpc_out=${REMESH_PROTO_GEN}
            --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin> ${file}
    DEPENDS ${file} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${rel}" VERBATIM)
  set(${out_var} ${${out_var}} ${o} PARENT_SCOPE)
endfunction()

remesh_grpc_proto(REMESH_PROTO_SRCS ${CMAKE_CURRENT_SOURCE_DIR}
                  ${CMAKE_CURRENT_SOURCE_DIR}/remesh/v1/remesh.proto)
remesh_grpc_proto(REMESH_PROTO_SRCS ${GRPC_PROTO_ROOT}
                  ${GRPC_PROTO_ROOT}/grpc/health/v1/health.proto)

add_library(remesh_proto STATIC ${REMESH_PROTO_SRCS})
add_library(remesh::proto ALIAS remesh_proto)
# Generated code is exempt from the project's warnings; SYSTEM keeps its headers quiet too.
target_include_directories(remesh_proto SYSTEM PUBLIC ${REMESH_PROTO_GEN})
target_compile_features(remesh_proto PUBLIC cxx_std_20)
target_link_libraries(remesh_proto PUBLIC gRPC::grpc++ protobuf::libprotobuf)
