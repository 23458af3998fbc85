remesh_add_bench(mesh_bench ${CMAKE_CURRENT_LIST_DIR}/mesh_bench.cpp)
