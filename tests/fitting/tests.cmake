remesh_add_test(fitting_unit_test
  ${CMAKE_CURRENT_LIST_DIR}/local_fit_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stencil_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/curvature_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/surface_fitter_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vertex_grid_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/robustness_test.cpp)
remesh_add_test(fitting_convergence_test ${CMAKE_CURRENT_LIST_DIR}/convergence_test.cpp)
remesh_add_test(walton_test ${CMAKE_CURRENT_LIST_DIR}/walton_test.cpp)
