remesh_add_test(optimize_test
  ${CMAKE_CURRENT_LIST_DIR}/angle_guard_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/energy_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/intersection_count_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/variational_step_test.cpp)
remesh_add_test(optimize_fig1_test ${CMAKE_CURRENT_LIST_DIR}/fig1_test.cpp)
remesh_add_test(optimize_fig5_test ${CMAKE_CURRENT_LIST_DIR}/fig5_test.cpp)
