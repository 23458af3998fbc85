# remesh::core — the remeshing library. No gRPC or protobuf here (it does not link them).
add_library(remesh_core STATIC)
add_library(remesh::core ALIAS remesh_core)
target_include_directories(remesh_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(remesh_core PUBLIC cxx_std_20)
target_link_libraries(remesh_core
  PUBLIC OpenMeshCore Eigen3::Eigen Threads::Threads
  PRIVATE remesh::warnings draco::draco nlohmann_json::nlohmann_json)
target_include_directories(remesh_core SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
# OpenMesh's Eigen traits need this to pick vector helpers for Eigen types.
target_compile_definitions(remesh_core PUBLIC _USE_MATH_DEFINES)

# Each module lists its own sources in core/<module>/sources.cmake (target_sources on remesh_core).
# The list is the layering, bottom first: a module includes only modules before it
# (docs/ARCHITECTURE.md §1.1).
foreach(module util mesh geometry io quality features shapes fitting ops optimize untangle adapt refine evolve pipeline report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/sources.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}/sources.cmake)
  endif()
endforeach()
