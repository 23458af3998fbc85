# remesh_add_test(NAME src...): one gtest executable, discovered by ctest.
function(remesh_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE remesh::core remesh::warnings GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    REMESH_REAL_DATA="${PROJECT_SOURCE_DIR}/tests/data"
    REMESH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# Each area lists its own tests in tests/<area>/tests.cmake.
foreach(area util mesh geometry io quality features shapes fitting ops optimize untangle adapt refine pipeline evolve report cli service python deploy fuzz hostile reliability load)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/tests.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${area}/tests.cmake)
  endif()
endforeach()
