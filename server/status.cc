#include "server/status.h"

#include <new>

#include "core/util/errors.h"

namespace remesh::server {

grpc::Status to_status(std::exception_ptr e, const CancelToken* token, CancelReason reason) {
  auto cancelled = [&](const std::string& what) {
    if (token && token->deadline_passed())
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "job time limit exceeded: " + what);
    if (reason == CancelReason::shutdown)
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down: " + what);
    return grpc::Status(grpc::StatusCode::CANCELLED, "job cancelled: " + what);
  };
  try {
    if (e) std::rethrow_exception(e);
    return grpc::Status::OK;
  } catch (const RpcError& x) {
    return {x.code, x.what()};
  } catch (const InvalidInput& x) {
    return {grpc::StatusCode::INVALID_ARGUMENT, x.what()};
  } catch (const TopologyError& x) {
    return {grpc::StatusCode::FAILED_PRECONDITION, x.what()};
  } catch (const LimitExceeded& x) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, x.what()};
  } catch (const Cancelled& x) {
    return cancelled(x.what());
  } catch (const SolverError& x) {
    if (token && token->is_cancelled()) return cancelled(x.what());
    return {grpc::StatusCode::INTERNAL, std::string("solver error: ") + x.what()};
  } catch (const std::bad_alloc&) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, "out of memory"};
  } catch (const std::exception& x) {
    if (token && token->is_cancelled()) return cancelled(x.what());
    return {grpc::StatusCode::INTERNAL, std::string("internal error: ") + x.what()};
  } catch (...) {
    return {grpc::StatusCode::INTERNAL, "internal error: unknown exception"};
  }
}

std::string code_name(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return "OK";
    case grpc::StatusCode::CANCELLED: return "CANCELLED";
    case grpc::StatusCode::UNKNOWN: return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED: return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED: return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS: return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: return "CODE_" + std::to_string(static_cast<int>(code));
  }
}

}  // namespace remesh::server
