#pragma once
/// @file server.h
/// Builds and runs the gRPC server around a RemesherService: listening port (port 0 = a free
/// one), optional TLS, health (grpc.health.v1, service "remesh.v1.Remesher"), reflection, an
/// optional plaintext health-only listener, and the graceful shutdown sequence
/// (docs/SERVICE-NOTES.md §1.8). Used by main.cc and by the service tests.

#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/server.h>

#include "server/remesh_service.h"

namespace remesh::server {

inline constexpr const char* kServiceName = "remesh.v1.Remesher";

struct ServerConfig {
  std::string listen = "127.0.0.1:50051";  ///< HOST:PORT; port 0 picks a free one
  int health_port = -1;                    ///< plaintext health-only listener (-1 = none, 0 = free)
  std::string tls_cert_pem;                ///< with tls_key_pem: serve TLS (PEM contents)
  std::string tls_key_pem;
  int max_streams = 16;                    ///< GRPC_ARG_MAX_CONCURRENT_STREAMS per connection
  int max_message_bytes = 4 << 20;         ///< per-message limit (mesh chunks are smaller)
  /// GOAWAY after this age so clients reconnect and spread over replicas (0 = off); the
  /// grace is the job time limit + 60 s so that running jobs are not cut.
  int max_connection_age_ms = 0;
  ServiceOptions service;
};

class Server {
 public:
  /// Builds and starts. @throws std::runtime_error when a port cannot be bound.
  explicit Server(ServerConfig config);
  ~Server();  ///< shutdown(0, 0) if still running
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const { return port_; }
  int health_port() const { return health_port_; }
  RemesherService& service() { return *service_; }
  grpc::Server& grpc_server() { return *server_; }

  /// Health of kServiceName and "" on every listener.
  void set_serving(bool serving);
  /// Graceful stop: NOT_SERVING, refuse new jobs, wait up to `drain` for queued/running jobs,
  /// cancel what is left, Shutdown(now + grace), stop the workers. Idempotent.
  void shutdown(std::chrono::milliseconds drain, std::chrono::milliseconds grace);

 private:
  std::unique_ptr<RemesherService> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<grpc::Server> health_server_;
  int port_ = 0;
  int health_port_ = 0;
  bool stopped_ = false;
};

}  // namespace remesh::server
