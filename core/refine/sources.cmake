target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/refine.cpp
  ${CMAKE_CURRENT_LIST_DIR}/high_order_io.cpp)
