remesh_add_bench(optimize_bench ${CMAKE_CURRENT_LIST_DIR}/optimize_bench.cpp)
