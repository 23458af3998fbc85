# Warnings as an INTERFACE target (no global flag edits).
add_library(remesh_warnings INTERFACE)
add_library(remesh::warnings ALIAS remesh_warnings)
# -Wno-maybe-uninitialized: GCC 12 false positive on OpenMesh's PropertyT<Eigen::Vector3d>::push_back
# (it pushes a default-constructed Eigen vector), reported from system headers after inlining.
target_compile_options(remesh_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
  # Designated initializers with default member initializers are the house style for Options.
  -Wno-missing-field-initializers
  $<$<BOOL:${REMESH_WERROR}>:-Werror>)
