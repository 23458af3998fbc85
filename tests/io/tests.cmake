remesh_add_test(io_test
  ${CMAKE_CURRENT_LIST_DIR}/obj_reader_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/formats_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/real_meshes_test.cpp)
