remesh_add_bench(quality_bench ${CMAKE_CURRENT_LIST_DIR}/quality_bench.cpp)
