remesh_add_test(features_test
  ${CMAKE_CURRENT_LIST_DIR}/boundary_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/crease_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/feature_model_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/real_features_test.cpp)
