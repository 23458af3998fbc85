remesh_add_test(evolve_test
  ${CMAKE_CURRENT_LIST_DIR}/lb_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mcf_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ellipsoid_test.cpp)
