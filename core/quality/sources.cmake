target_sources(remesh_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/quality.cpp
  ${CMAKE_CURRENT_LIST_DIR}/predicates.cpp ${CMAKE_CURRENT_LIST_DIR}/self_intersection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/self_intersection_index.cpp
  ${CMAKE_CURRENT_LIST_DIR}/intersection_guard.cpp ${CMAKE_CURRENT_LIST_DIR}/mesh_distance.cpp)
# The expansion arithmetic needs every product and sum rounded on its own: no fused contraction.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/predicates.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
