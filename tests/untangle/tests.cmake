remesh_add_test(untangle_fig4_test ${CMAKE_CURRENT_LIST_DIR}/fig4_test.cpp)
