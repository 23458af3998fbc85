remesh_add_bench(evolve_bench ${CMAKE_CURRENT_LIST_DIR}/evolve_bench.cpp)
