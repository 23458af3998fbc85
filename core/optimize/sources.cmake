target_sources(remesh_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/isometry_energy.cpp
  ${CMAKE_CURRENT_LIST_DIR}/optimize.cpp
  ${CMAKE_CURRENT_LIST_DIR}/smoothing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/step_scaling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/variational_step.cpp)
