target_sources(remesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/tri_mesh.cpp ${CMAKE_CURRENT_LIST_DIR}/attributes.cpp ${CMAKE_CURRENT_LIST_DIR}/validate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/repair.cpp)
