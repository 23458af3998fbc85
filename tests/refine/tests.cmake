remesh_add_test(refine_test ${CMAKE_CURRENT_LIST_DIR}/refine_test.cpp)
