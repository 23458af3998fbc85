# remesh_add_bench(NAME src...): a benchmark program (prints figures; never a test).
function(remesh_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE remesh::core remesh::warnings benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    REMESH_REAL_DATA="${PROJECT_SOURCE_DIR}/tests/data")
endfunction()

# Each area lists its benchmarks in bench/<area>.cmake.
foreach(area mesh quality io fitting optimize adapt evolve features job service)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
  endif()
endforeach()
