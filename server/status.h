#pragma once
/// @file status.h
/// The one mapping from exceptions to grpc::Status (docs/STYLE.md §4.8). Every failure of the
/// service, core exception or server-side condition, goes through to_status().

#include <exception>
#include <stdexcept>
#include <string>

#include <grpcpp/support/status.h>

#include "core/util/cancel.h"

namespace remesh::server {

/// A server-side condition with its own status code (auth, draining, protocol, queue full).
struct RpcError : std::runtime_error {
  RpcError(grpc::StatusCode code, const std::string& message)
      : std::runtime_error(message), code(code) {}
  grpc::StatusCode code;
};

/// Why a job's CancelToken was cancelled (the token itself only knows "cancelled").
enum class CancelReason { none, client, shutdown };

/// Maps the exception `e` to a status:
///   InvalidInput -> INVALID_ARGUMENT, TopologyError -> FAILED_PRECONDITION,
///   LimitExceeded -> RESOURCE_EXHAUSTED, SolverError -> INTERNAL,
///   Cancelled -> DEADLINE_EXCEEDED when the token's deadline passed, UNAVAILABLE when the
///   server is shutting down, CANCELLED otherwise; RpcError -> its code;
///   std::bad_alloc -> RESOURCE_EXHAUSTED; anything else -> INTERNAL.
/// A Cancelled-like state is also detected when `token` says so although another exception
/// escaped (e.g. a stage noticing the deadline by itself).
grpc::Status to_status(std::exception_ptr e, const CancelToken* token = nullptr,
                       CancelReason reason = CancelReason::none);

/// "INVALID_ARGUMENT", "OK", ... (for logs and the CLI).
std::string code_name(grpc::StatusCode code);

}  // namespace remesh::server
