remesh_add_bench(job_bench ${CMAKE_CURRENT_LIST_DIR}/job_bench.cpp)
