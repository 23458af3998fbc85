remesh_add_test(ops_test ${CMAKE_CURRENT_LIST_DIR}/edge_flip_test.cpp)
