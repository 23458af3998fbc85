# Fuzzing (docs/STYLE.md §4 item 15): one libFuzzer executable per input path, built only when
# REMESH_FUZZ is on (clang; CMAKE_CXX_FLAGS carries -fsanitize=fuzzer-no-link,address,undefined).
# scripts/fuzz.sh configures build-fuzz, builds these, seeds the corpora with fuzz_seed and runs
# each target for FUZZ_SECONDS. With REMESH_FUZZ_CTEST=ON each target is also a short ctest
# (REMESH_FUZZ_RUNTIME seconds, default 10) over its seed corpus.
option(REMESH_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(REMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "REMESH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(REMESH_FUZZ_RUNTIME 10 CACHE STRING "Seconds per fuzz target when run as a ctest")
  option(REMESH_FUZZ_CTEST "Register each fuzz target as a short ctest" OFF)

  add_library(remesh_fuzz_common STATIC ${CMAKE_CURRENT_LIST_DIR}/fuzz_common.cpp)
  target_include_directories(remesh_fuzz_common PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(remesh_fuzz_common PUBLIC remesh::core PRIVATE remesh::warnings)

  add_executable(fuzz_seed ${CMAKE_CURRENT_LIST_DIR}/fuzz_seed.cpp)
  target_link_libraries(fuzz_seed PRIVATE remesh::core remesh::warnings)

  set(REMESH_FUZZ_TARGETS "")
  # remesh_add_fuzzer(name corpus src...): corpus = the fuzz_seed sub-folder of its seeds.
  function(remesh_add_fuzzer name corpus)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE remesh_fuzz_common remesh::core remesh::warnings)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_property(GLOBAL APPEND PROPERTY REMESH_FUZZ_TARGETS ${name})
    if(REMESH_FUZZ_CTEST)
      set(dir ${CMAKE_BINARY_DIR}/fuzz-corpus/${name})
      add_test(NAME fuzz.${name}
        COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                $<TARGET_FILE:${name}> -max_total_time=${REMESH_FUZZ_RUNTIME} -rss_limit_mb=2048
                -timeout=10 -max_len=65536 ${dir} ${CMAKE_BINARY_DIR}/fuzz-seeds/${corpus})
      set_tests_properties(fuzz.${name} PROPERTIES FIXTURES_REQUIRED fuzz_seeds
        TIMEOUT 120 LABELS fuzz)
    endif()
  endfunction()

  remesh_add_fuzzer(obj_fuzz obj ${CMAKE_CURRENT_LIST_DIR}/obj_fuzz.cpp)
  remesh_add_fuzzer(draco_fuzz draco ${CMAKE_CURRENT_LIST_DIR}/draco_fuzz.cpp)
  remesh_add_fuzzer(glb_fuzz glb ${CMAKE_CURRENT_LIST_DIR}/glb_fuzz.cpp)
  remesh_add_fuzzer(openmesh_fuzz openmesh ${CMAKE_CURRENT_LIST_DIR}/openmesh_fuzz.cpp)
  remesh_add_fuzzer(job_options_fuzz job_options ${CMAKE_CURRENT_LIST_DIR}/job_options_fuzz.cpp)
  remesh_add_fuzzer(pipeline_fuzz pipeline ${CMAKE_CURRENT_LIST_DIR}/pipeline_fuzz.cpp)
  # The service's job-spec path on wire bytes (RemeshRequest/RemeshEvent -> proto_convert ->
  # validate_options): only when the service libraries are configured (REMESH_BUILD_SERVICE=ON;
  # scripts/fuzz.sh does so unless FUZZ_SERVICE=0). fuzz_seed then also writes its seeds.
  if(TARGET remesh_proto_convert)
    remesh_add_fuzzer(job_spec_fuzz job_spec ${CMAKE_CURRENT_LIST_DIR}/job_spec_fuzz.cpp)
    target_link_libraries(job_spec_fuzz PRIVATE remesh::proto_convert remesh::proto)
    target_link_libraries(fuzz_seed PRIVATE remesh::proto)
    target_compile_definitions(fuzz_seed PRIVATE REMESH_FUZZ_PROTO=1)
  endif()

  if(REMESH_FUZZ_CTEST)
    add_test(NAME fuzz.seed COMMAND fuzz_seed ${CMAKE_BINARY_DIR}/fuzz-seeds
             ${PROJECT_SOURCE_DIR}/tests/data)
    set_tests_properties(fuzz.seed PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)
  endif()
endif()
