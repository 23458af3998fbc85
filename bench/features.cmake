remesh_add_bench(features_bench ${CMAKE_CURRENT_LIST_DIR}/features_bench.cpp)
