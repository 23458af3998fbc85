target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/adapt.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cover.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sizing.cpp)
