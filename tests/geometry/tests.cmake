remesh_add_test(geometry_test ${CMAKE_CURRENT_LIST_DIR}/angles_test.cpp ${CMAKE_CURRENT_LIST_DIR}/frame_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vertex_normals_test.cpp)
