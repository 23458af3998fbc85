#pragma once
/// @file alloc_tracker.h
/// Measures heap use through the global operator new/delete, which alloc_tracker.cpp replaces
/// in the test executable (libdraco, OpenMesh and libstdc++ allocate through it too). Used to
/// check that a "bomb" is refused before its claimed size is allocated.

#include <cstddef>

namespace remesh::hostile {

/// Peak of the bytes live through operator new since construction, above the level then.
class AllocationScope {
 public:
  AllocationScope();
  ~AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  size_t peak_bytes() const;
  /// The largest single request seen inside the scope.
  size_t largest_request() const;
};

}  // namespace remesh::hostile
