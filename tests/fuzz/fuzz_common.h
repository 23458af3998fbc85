#pragma once
/// @file fuzz_common.h
/// Shared by the libFuzzer targets: the input cap, the limits every decoder runs under, and
/// the rule "only the core's typed exceptions may escape a decoder".

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>
#include <typeinfo>

#include "core/io/mesh_io.h"
#include "core/util/errors.h"

namespace remesh::fuzz {

/// Inputs above this are ignored (assimp's per-format fuzzers do the same).
inline constexpr size_t kMaxInput = size_t{1} << 20;

/// Limits as a server would set them: a 1 MiB input must never build more than this.
inline io::DecodeOptions fuzz_limits() { return {.max_vertices = 2'000'000, .max_faces = 4'000'000}; }

[[noreturn]] inline void die(const char* what, const char* detail) {
  std::fprintf(stderr, "FUZZ INVARIANT VIOLATED: %s: %s\n", what, detail);
  std::abort();
}

/// Runs f(); the documented exceptions (InvalidInput, TopologyError, LimitExceeded) are fine,
/// anything else (std::bad_alloc, std::length_error, std::out_of_range, ...) is a defect.
template <class F>
void expect_typed_errors(const char* where, F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    if (std::string_view(e.what()).empty()) die(where, "InvalidInput with an empty message");
  } catch (const TopologyError& e) {
    if (std::string_view(e.what()).empty()) die(where, "TopologyError with an empty message");
  } catch (const LimitExceeded&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: untyped exception %s: %s\n", where, typeid(e).name(), e.what());
    die(where, "exception outside InvalidInput/TopologyError/LimitExceeded");
  }
}

/// Post-conditions of a successful decode: no deleted elements, finite points, every face a
/// triangle, and the mesh re-encodes and decodes to the same counts (OBJ is exact).
void check_decoded(const TriMesh& mesh);

}  // namespace remesh::fuzz
