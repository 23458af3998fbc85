remesh_add_test(io_test
  ${CMAKE_CURRENT_LIST_DIR}/obj_reader_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/formats_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/real_meshes_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_reader_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_corpus_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_peek_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/attributes_io_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/materials_io_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_materials_test.cpp)
target_link_libraries(io_test PRIVATE nlohmann_json::nlohmann_json)

# GLB written by remesh-client, read by independent readers (a glTF parser from the
# specification, Debian's draco_decoder for the Draco payload); Python standard library only.
add_test(NAME glb_interop_test
  COMMAND python3 ${CMAKE_CURRENT_LIST_DIR}/glb_interop_test.py $<TARGET_FILE:remesh-client>
          ${PROJECT_SOURCE_DIR}/tests/data/fandisk.obj ${CMAKE_CURRENT_BINARY_DIR}/glb_interop)
set_tests_properties(glb_interop_test PROPERTIES TIMEOUT 120 LABELS "io;cli")

# glTF: every GLB we write (plain and Draco, and io_test's GLBs with materials) through the
# Khronos glTF-Validator (node and tests/tools/gltf, installed by scripts/deps.sh --test; the
# test fails without them), jobs on
# corpus files through remesh-client, and the symbol isolation of tinygltf from libdraco's copy.
add_test(NAME glb_validator_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/glb_validator_test.sh $<TARGET_FILE:remesh-client>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/glb_validator $<TARGET_FILE:io_test>)
set_tests_properties(glb_validator_test PROPERTIES TIMEOUT 300 LABELS "io;cli")
add_test(NAME gltf_corpus_cli_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/gltf_corpus_cli_test.sh $<TARGET_FILE:remesh-client>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gltf_corpus_cli)
set_tests_properties(gltf_corpus_cli_test PROPERTIES TIMEOUT 300 LABELS "io;cli")
add_test(NAME gltf_symbols_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/gltf_symbols_test.sh $<TARGET_FILE:remesh-client>
          $<TARGET_FILE:io_test>)
set_tests_properties(gltf_symbols_test PROPERTIES TIMEOUT 60 LABELS "io")
# Textured GLBs made by other tools (glTF-Transform's checkerboard cube; obj2gltf's GLB of spot
# with its UV seams), remeshed, render as before: three.js in headless Chromium, one camera,
# mean pixel difference under 2 % (the pictures stay in glb_render_<case>/).
foreach(case cube spot)
  add_test(NAME glb_render_${case}_test
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/glb_render_test.sh $<TARGET_FILE:remesh-client>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/glb_render_${case} ${case})
  set_tests_properties(glb_render_${case}_test PROPERTIES TIMEOUT 180 LABELS "io;cli" SKIP_RETURN_CODE 77)
endforeach()
