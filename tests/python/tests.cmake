# The Python client (client/python, package remesh_client): unittest modules run by
# run_tests.sh with the first python3 that has grpc, protobuf and numpy (Debian's are in
# /usr/bin/python3's path; a python3 earlier in PATH may lack them). The tests start their own
# remesh-server processes on 127.0.0.1:0 (--port-file) and stop them. Exit 77 = skipped: no
# such python3, trimesh missing (python_client_trimesh), protoc / grpc_python_plugin missing
# or another version (python_client_stubs), pip missing (python_client_install), mypy missing
# (python_client_types).
if(REMESH_BUILD_SERVICE)
  foreach(t roundtrip errors cli batch trimesh stubs install options types attributes)
    add_test(NAME python_client_${t}
      COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/run_tests.sh $<TARGET_FILE:remesh-server> test_${t})
    set_tests_properties(python_client_${t} PROPERTIES
      TIMEOUT 180 SKIP_RETURN_CODE 77 LABELS "python;service")
  endforeach()
endif()
