remesh_add_bench(fitting_bench ${CMAKE_CURRENT_LIST_DIR}/fitting_bench.cpp)
