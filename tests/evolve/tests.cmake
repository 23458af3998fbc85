remesh_add_test(evolve_test
  ${CMAKE_CURRENT_LIST_DIR}/lb_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mcf_test.cpp)
# The adaptation case needs core/adapt, core/ops and core/optimize (§11.4).
if(EXISTS ${PROJECT_SOURCE_DIR}/core/adapt/adapt.h AND EXISTS ${PROJECT_SOURCE_DIR}/core/ops/edge_flip.h
   AND EXISTS ${PROJECT_SOURCE_DIR}/core/optimize/variational_step.h)
  target_sources(evolve_test PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/ellipsoid_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/remesh_hook_support.cpp)
endif()
