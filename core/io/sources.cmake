target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/mesh_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_builder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_peek.cpp
  ${CMAKE_CURRENT_LIST_DIR}/obj_attributes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/obj_format.cpp
  ${CMAKE_CURRENT_LIST_DIR}/obj_lexer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/obj_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/draco_format.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_format.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_accessors.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_tinygltf.cpp
  ${CMAKE_CURRENT_LIST_DIR}/openmesh_formats.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ply_format.cpp)
