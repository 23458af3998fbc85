remesh_add_bench(io_bench ${CMAKE_CURRENT_LIST_DIR}/io_bench.cpp)
