target_sources(remesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/parallel.cpp)
