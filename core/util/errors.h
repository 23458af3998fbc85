#pragma once
/// @file errors.h
/// Typed exceptions of the core. The server maps them to gRPC status codes in one place:
/// InvalidInput -> INVALID_ARGUMENT, TopologyError -> FAILED_PRECONDITION,
/// LimitExceeded -> RESOURCE_EXHAUSTED, Cancelled -> CANCELLED, SolverError -> INTERNAL.

#include <stdexcept>
#include <string>

namespace remesh {

/// Bad bytes, bad parameters or a mesh that violates a precondition; the message says what
/// and where (file line, vertex/face index, parameter name).
struct InvalidInput : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};
/// A mesh that is readable but cannot be remeshed (e.g. non-manifold).
struct TopologyError : std::logic_error {
  using std::logic_error::logic_error;
};
/// A configured limit (size, vertices, iterations, time) was exceeded.
struct LimitExceeded : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// The job was cancelled through its CancelToken.
struct Cancelled : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// An unrecoverable numerical failure.
struct SolverError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace remesh
