remesh_add_test(util_test ${CMAKE_CURRENT_LIST_DIR}/parallel_test.cpp)
