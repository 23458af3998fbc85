# Deployment files (docker/): structural checks of the Kubernetes manifests, compose.yaml and
# the Dockerfile against each other; no cluster or container engine needed. Needs python3
# with PyYAML (Debian: python3-yaml); without it the tests are reported as skipped (rc 77).
# The container build/run test is scripts/container-test.sh (root + podman; not a ctest).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(REMESH_DEPLOY_PYTHON ${Python3_EXECUTABLE})
else()
  set(REMESH_DEPLOY_PYTHON python3)
endif()
add_test(NAME deploy_yaml
         COMMAND ${REMESH_DEPLOY_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_k8s.py ${PROJECT_SOURCE_DIR}/docker)
add_test(NAME deploy_yaml_selftest
         COMMAND ${REMESH_DEPLOY_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_k8s.py --self-test ${PROJECT_SOURCE_DIR}/docker)
set_tests_properties(deploy_yaml deploy_yaml_selftest PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS "deploy")
