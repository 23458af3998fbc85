# Every third-party lookup, in one place; all from Debian 12 packages (scripts/deps.sh).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# OpenMesh ships no version file: never pass a version here.
find_package(OpenMesh CONFIG REQUIRED)
find_package(draco CONFIG REQUIRED)
# glTF: tinygltf's header only (libtinygltf-dev), compiled in one file of core/io with hidden
# visibility; its JSON library is the system nlohmann json (nlohmann-json3-dev). Never link
# Debian's libtinygltf.so: its exported copy could take over libdraco's own tinygltf calls.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
if(REMESH_BUILD_SERVICE)
  find_package(Protobuf REQUIRED)          # module mode: protobuf::libprotobuf, protobuf::protoc
  # Debian's gRPC config needs libgrpc++-dev and protobuf-compiler-grpc installed together.
  find_package(gRPC CONFIG REQUIRED)
  set(GRPC_PROTO_ROOT "/usr/share/grpc-proto" CACHE PATH "Debian package grpc-proto")
endif()
if(REMESH_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
endif()
if(REMESH_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
