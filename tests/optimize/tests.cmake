remesh_add_test(optimize_test
  ${CMAKE_CURRENT_LIST_DIR}/energy_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/variational_step_test.cpp)
