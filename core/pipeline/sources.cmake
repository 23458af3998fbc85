target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/attribute_stage.cpp
  ${CMAKE_CURRENT_LIST_DIR}/measure.cpp
  ${CMAKE_CURRENT_LIST_DIR}/metrics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/options.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pipeline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/remesh_stages.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stages.cpp)
