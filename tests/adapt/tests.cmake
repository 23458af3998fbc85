remesh_add_test(adapt_test ${CMAKE_CURRENT_LIST_DIR}/adapt_test.cpp)
remesh_add_test(adapt_table1_test ${CMAKE_CURRENT_LIST_DIR}/table1_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/remesh_loop_support.cpp)
remesh_add_test(adapt_sizing_test ${CMAKE_CURRENT_LIST_DIR}/sizing_test.cpp)
remesh_add_test(adapt_cover_test ${CMAKE_CURRENT_LIST_DIR}/cover_test.cpp)
