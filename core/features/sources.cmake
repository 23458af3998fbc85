target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/feature_curves.cpp
  ${CMAKE_CURRENT_LIST_DIR}/features.cpp)
