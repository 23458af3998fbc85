# Load/soak program (tests/load/load_soak.cpp): 32 concurrent clients, mixed jobs against a
# 2-worker remesh-server child process. The full soak is run by hand:
#   build/bin/load_soak --server-bin build/bin/remesh-server --jobs 300 --rounds 3
# A short version (60 jobs, 2 rounds) is a ctest.
if(REMESH_BUILD_SERVICE)
  add_executable(load_soak ${CMAKE_CURRENT_LIST_DIR}/load_soak.cpp)
  target_link_libraries(load_soak PRIVATE remesh::client remesh::core remesh::warnings Threads::Threads)
  add_dependencies(load_soak remesh-server)
  add_test(NAME load_soak_short
    COMMAND load_soak --server-bin $<TARGET_FILE:remesh-server> --clients 32 --jobs 60 --rounds 2)
  set_tests_properties(load_soak_short PROPERTIES TIMEOUT 180 LABELS "load")
endif()
