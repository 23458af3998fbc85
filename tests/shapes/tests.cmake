remesh_add_test(shapes_test
  ${CMAKE_CURRENT_LIST_DIR}/surfaces_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/parse_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/generators_test.cpp)
