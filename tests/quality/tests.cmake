remesh_add_test(quality_test ${CMAKE_CURRENT_LIST_DIR}/quality_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/self_intersection_test.cpp ${CMAKE_CURRENT_LIST_DIR}/self_intersection_index_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/predicates_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/intersection_guard_test.cpp ${CMAKE_CURRENT_LIST_DIR}/mesh_distance_test.cpp)
