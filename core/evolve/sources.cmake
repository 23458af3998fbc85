target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/laplace_beltrami.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mcf.cpp)
