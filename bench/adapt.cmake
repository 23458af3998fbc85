remesh_add_bench(adapt_bench ${CMAKE_CURRENT_LIST_DIR}/adapt_bench.cpp)
