remesh_add_test(pipeline_test ${CMAKE_CURRENT_LIST_DIR}/metrics_test.cpp
                ${CMAKE_CURRENT_LIST_DIR}/options_test.cpp)
remesh_add_test(pipeline_stages_test ${CMAKE_CURRENT_LIST_DIR}/pipeline_test.cpp)
remesh_add_test(pipeline_remesh_stages_test ${CMAKE_CURRENT_LIST_DIR}/remesh_stages_test.cpp)
remesh_add_test(pipeline_real_test ${CMAKE_CURRENT_LIST_DIR}/real_meshes_test.cpp)
remesh_add_test(pipeline_attributes_test ${CMAKE_CURRENT_LIST_DIR}/attributes_test.cpp)
