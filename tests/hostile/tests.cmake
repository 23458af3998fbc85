# Hostile and malformed inputs (decoders, job options, pipeline preconditions, scale).
# alloc_tracker.cpp replaces the global operator new of this executable (bomb tests measure
# what a decoder allocates before refusing).
remesh_add_test(hostile_test
  ${CMAKE_CURRENT_LIST_DIR}/alloc_tracker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/decode_hostile_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/decode_bomb_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/job_hostile_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scale_hostile_test.cpp)
