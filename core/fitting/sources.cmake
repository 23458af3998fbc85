target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/curvature.cpp
  ${CMAKE_CURRENT_LIST_DIR}/field_transfer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/local_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reconstruction.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stencil.cpp
  ${CMAKE_CURRENT_LIST_DIR}/surface_fitter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/surface_fitter_locate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vertex_grid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/walton.cpp)
