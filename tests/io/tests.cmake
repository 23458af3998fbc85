remesh_add_test(io_test
  ${CMAKE_CURRENT_LIST_DIR}/obj_reader_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/formats_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/real_meshes_test.cpp)

# GLB written by remesh-client, read by independent readers (a glTF parser from the
# specification, Debian's draco_decoder for the Draco payload); Python standard library only.
add_test(NAME glb_interop_test
  COMMAND python3 ${CMAKE_CURRENT_LIST_DIR}/glb_interop_test.py $<TARGET_FILE:remesh-client>
          ${PROJECT_SOURCE_DIR}/tests/data/fandisk.obj ${CMAKE_CURRENT_BINARY_DIR}/glb_interop)
set_tests_properties(glb_interop_test PROPERTIES TIMEOUT 120 LABELS "io;cli")
