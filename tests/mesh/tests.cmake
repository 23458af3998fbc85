remesh_add_test(mesh_test ${CMAKE_CURRENT_LIST_DIR}/validate_test.cpp ${CMAKE_CURRENT_LIST_DIR}/repair_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/move_test.cpp)
