remesh_add_test(util_test ${CMAKE_CURRENT_LIST_DIR}/parallel_test.cpp ${CMAKE_CURRENT_LIST_DIR}/disjoint_sets_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/format_test.cpp)
