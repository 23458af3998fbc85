target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/feature_shapes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/implicit_surface.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reference_surfaces.cpp
  ${CMAKE_CURRENT_LIST_DIR}/generators.cpp)
