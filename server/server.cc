#include "server/server.h"

#include <stdexcept>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

namespace remesh::server {
namespace {

std::string host_of(const std::string& listen) {
  const auto colon = listen.rfind(':');
  return colon == std::string::npos ? listen : listen.substr(0, colon);
}

}  // namespace

Server::Server(ServerConfig config) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  const bool tls = !config.tls_cert_pem.empty() || !config.tls_key_pem.empty();
  if (tls && (config.tls_cert_pem.empty() || config.tls_key_pem.empty()))
    throw std::runtime_error("TLS needs both a certificate and a key");
  config.service.tls = tls;
  config.service.max_streams = config.max_streams;
  config.service.max_message_bytes = static_cast<uint32_t>(config.max_message_bytes);
  service_ = std::make_unique<RemesherService>(std::move(config.service));

  std::shared_ptr<grpc::ServerCredentials> creds = grpc::InsecureServerCredentials();
  if (tls) {
    grpc::SslServerCredentialsOptions opts;
    opts.pem_key_cert_pairs.push_back({config.tls_key_pem, config.tls_cert_pem});
    creds = grpc::SslServerCredentials(opts);
  }
  grpc::ServerBuilder b;
  b.AddListeningPort(config.listen, creds, &port_);
  b.RegisterService(service_.get());
  b.SetMaxReceiveMessageSize(config.max_message_bytes);
  b.SetMaxSendMessageSize(config.max_message_bytes);
  b.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, config.max_streams);
  b.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, 60000);
  b.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20000);
  b.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  b.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 10000);
  if (config.max_connection_age_ms > 0) {
    b.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, config.max_connection_age_ms);
    const double grace_s = service_->options().job_time_limit_s > 0
                               ? service_->options().job_time_limit_s + 60
                               : 24 * 3600.0;
    b.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS, static_cast<int>(grace_s * 1000));
  }
  server_ = b.BuildAndStart();
  if (!server_ || port_ == 0) {
    service_->stop();
    throw std::runtime_error("cannot listen on " + config.listen);
  }
  if (config.health_port >= 0) {
    grpc::ServerBuilder hb;
    const std::string addr = host_of(config.listen) + ":" + std::to_string(config.health_port);
    hb.AddListeningPort(addr, grpc::InsecureServerCredentials(), &health_port_);
    health_server_ = hb.BuildAndStart();
    if (!health_server_ || health_port_ == 0) {
      server_->Shutdown();
      service_->stop();
      throw std::runtime_error("cannot listen (health) on " + addr);
    }
  }
  set_serving(true);
}

Server::~Server() { shutdown(std::chrono::milliseconds(0), std::chrono::milliseconds(0)); }

void Server::set_serving(bool serving) {
  for (grpc::Server* s : {server_.get(), health_server_.get()}) {
    if (!s) continue;
    if (auto* h = s->GetHealthCheckService()) {
      h->SetServingStatus(kServiceName, serving);
      h->SetServingStatus(serving);
    }
  }
}

void Server::shutdown(std::chrono::milliseconds drain, std::chrono::milliseconds grace) {
  if (stopped_) return;
  stopped_ = true;
  set_serving(false);
  service_->begin_drain();
  if (!service_->wait_idle(std::chrono::steady_clock::now() + drain)) service_->cancel_all();
  server_->Shutdown(std::chrono::system_clock::now() + grace);
  if (health_server_) health_server_->Shutdown(std::chrono::system_clock::now());
  service_->stop();
}

}  // namespace remesh::server
