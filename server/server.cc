#include "server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "auth.h"
#include "convert/convert.h"
#include "services/request_errors.h"

namespace skeletonlab::server {

bool IsLoopback(const std::string& listen) {
  if (listen.rfind("unix:", 0) == 0) return true;
  std::string host = listen;
  std::size_t colon = listen.rfind(':');
  if (colon != std::string::npos) host = listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

namespace {

StatusOr<std::string> ReadPemFile(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Status::InvalidArgument(std::string("cannot read the TLS ") + what + " file " + path)
        .WithReason("TLS_FILE");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN") == std::string::npos)
    return Status::InvalidArgument(std::string("the TLS ") + what + " file " + path +
                                   " holds no PEM block")
        .WithReason("TLS_FILE");
  return text.str();
}

// Whether the PEM private key belongs to the first certificate of the chain.
Status CheckKeyPair(const std::string& cert_pem, const std::string& key_pem) {
  BIO* cert_bio = BIO_new_mem_buf(cert_pem.data(), static_cast<int>(cert_pem.size()));
  BIO* key_bio = BIO_new_mem_buf(key_pem.data(), static_cast<int>(key_pem.size()));
  X509* cert = cert_bio ? PEM_read_bio_X509(cert_bio, nullptr, nullptr, nullptr) : nullptr;
  EVP_PKEY* key = key_bio ? PEM_read_bio_PrivateKey(key_bio, nullptr, nullptr, nullptr) : nullptr;
  Status st = Status::Ok();
  if (!cert) {
    st = Status::InvalidArgument("the TLS certificate file holds no readable certificate")
             .WithReason("TLS_FILE");
  } else if (!key) {
    st = Status::InvalidArgument(
             "the TLS key file holds no readable private key (encrypted "
             "keys are not supported)")
             .WithReason("TLS_FILE");
  } else if (X509_check_private_key(cert, key) != 1) {
    st = Status::InvalidArgument("the TLS key does not belong to the certificate")
             .WithReason("TLS_FILE");
  }
  X509_free(cert);
  EVP_PKEY_free(key);
  BIO_free(cert_bio);
  BIO_free(key_bio);
  return st;
}

// Where other instances reach this one: --advertise, or the listening
// address with the bound port when it asked for any (port 0).
std::string AdvertisedAddress(const ServerOptions& o, int bound_port) {
  if (!o.advertise.empty()) return o.advertise;
  if (o.listen.rfind("unix:", 0) == 0 || bound_port == 0) return o.listen;
  std::size_t colon = o.listen.rfind(':');
  if (colon == std::string::npos) return o.listen;
  return o.listen.substr(0, colon) + ":" + std::to_string(bound_port);
}

// How this instance calls the others: TLS when it serves TLS, trusting the
// certificates its own --tls-cert chain vouches for (the instances of one
// deployment share a certificate or its CA) and presenting its certificate
// as a client certificate (for --tls-client-ca).
StatusOr<std::shared_ptr<grpc::ChannelCredentials>> PeerCredentials(const ServerOptions& o) {
  if (o.tls_cert.empty()) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions ssl;
  SKL_ASSIGN_OR_RETURN(ssl.pem_root_certs, ReadPemFile(o.tls_cert, "certificate"));
  SKL_ASSIGN_OR_RETURN(ssl.pem_private_key, ReadPemFile(o.tls_key, "key"));
  ssl.pem_cert_chain = ssl.pem_root_certs;
  return grpc::SslCredentials(ssl);
}

// The listening credentials: TLS when a certificate is given.
StatusOr<std::shared_ptr<grpc::ServerCredentials>> Credentials(const ServerOptions& o) {
  if (o.tls_cert.empty() != o.tls_key.empty())
    return Status::InvalidArgument("TLS needs both --tls-cert and --tls-key")
        .WithReason("TLS_FILE");
  if (o.tls_cert.empty()) {
    if (!o.tls_client_ca.empty())
      return Status::InvalidArgument("--tls-client-ca needs --tls-cert and --tls-key")
          .WithReason("TLS_FILE");
    return grpc::InsecureServerCredentials();
  }
  grpc::SslServerCredentialsOptions ssl;
  grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
  SKL_ASSIGN_OR_RETURN(pair.cert_chain, ReadPemFile(o.tls_cert, "certificate"));
  SKL_ASSIGN_OR_RETURN(pair.private_key, ReadPemFile(o.tls_key, "key"));
  SKL_RETURN_IF_ERROR(CheckKeyPair(pair.cert_chain, pair.private_key));
  ssl.pem_key_cert_pairs.push_back(std::move(pair));
  if (!o.tls_client_ca.empty()) {
    SKL_ASSIGN_OR_RETURN(ssl.pem_root_certs, ReadPemFile(o.tls_client_ca, "client CA"));
    ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  } else {
    ssl.client_certificate_request = GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE;
  }
  return grpc::SslServerCredentials(ssl);
}

}  // namespace

StatusOr<std::unique_ptr<SkeletonLabServer>> SkeletonLabServer::Start(const ServerOptions& o) {
  if (!IsLoopback(o.listen) && !o.insecure && o.auth_file.empty())
    return Status::FailedPrecondition(
        "refusing to listen on " + o.listen +
        " without authentication: give an --auth-file, use a loopback address or a Unix "
        "socket, or pass --insecure");
  SKL_ASSIGN_OR_RETURN(std::shared_ptr<grpc::ServerCredentials> credentials, Credentials(o));
  std::unique_ptr<Identity> identity;
  const AuthIdentity* auth = nullptr;
  if (!o.auth_file.empty()) {
    SKL_ASSIGN_OR_RETURN(std::unique_ptr<AuthIdentity> a,
                         AuthIdentity::Open(o.auth_file, o.auth_recheck));
    auth = a.get();
    identity = std::move(a);
  } else {
    identity = std::make_unique<LocalIdentity>();
  }
  std::unique_ptr<SkeletonLabServer> s(new SkeletonLabServer());
  if (o.store_uri.empty()) {
    SKL_ASSIGN_OR_RETURN(s->store_, OpenSqliteStore(o.data_dir, o.sync));
  } else {
    PostgresOptions pg;
    pg.address = AdvertisedAddress(o, 0);
    pg.lease_ms = std::max<std::int64_t>(o.lease.count(), 100);
    SKL_ASSIGN_OR_RETURN(s->store_, OpenPostgresStore(o.store_uri, pg));
  }
  if (s->store_->shared()) {
    SKL_ASSIGN_OR_RETURN(std::shared_ptr<grpc::ChannelCredentials> peers, PeerCredentials(o));
    s->forwarder_ = std::make_unique<Forwarder>(std::move(peers));
  }
  s->pool_ = std::make_unique<WorkPool>(o.max_work_threads);
  ServerShared shared;
  shared.pool = s->pool_.get();
  shared.store = s->store_.get();
  shared.clipboards = &s->clipboards_;
  shared.watch_queue = o.watch_queue;
  shared.max_nodes = o.max_nodes;
  shared.max_batch = o.max_batch;
  shared.max_history_bytes = o.max_history_bytes;
  shared.max_server_history_bytes = o.max_server_history_bytes;
  shared.history_share->store(std::min(o.max_history_bytes, o.max_server_history_bytes));
  s->registry_ = std::make_unique<Registry>(shared, /*enforce_access=*/identity->authenticates());
  SKL_RETURN_IF_ERROR(s->registry_->RepairListings());
  s->identity_ = std::move(identity);
  s->env_.registry = s->registry_.get();
  s->env_.identity = s->identity_.get();
  s->env_.limits = o.limits;
  s->env_.shutting_down = &s->shutting_down_;
  s->env_.pool = s->pool_.get();
  s->env_.forwarder = s->forwarder_.get();
  if (s->forwarder_) {
    Forwarder* forwarder = s->forwarder_.get();
    s->registry_->OnTaken([forwarder](const std::string& id) { forwarder->DocumentTaken(id); });
  }
  s->services_.push_back(MakeDocumentService(&s->env_));
  s->services_.push_back(MakeEditService(&s->env_));
  s->services_.push_back(MakeHistoryService(&s->env_));
  s->services_.push_back(MakeCollaborationService(&s->env_));
  s->services_.push_back(MakeMeshService(&s->env_));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  // One server per port: never share a port with another process.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddListeningPort(o.listen, credentials, &s->port_);
  builder.SetMaxReceiveMessageSize(
      static_cast<int>(std::min<std::size_t>(o.max_message_bytes, INT32_MAX)));
  if (o.max_streams_per_connection > 0)
    builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, o.max_streams_per_connection);
  builder.SetMaxSendMessageSize(1 << 30);
  for (auto& svc : s->services_) builder.RegisterService(svc.get());
  // A request gRPC cannot parse is refused as INVALID_ARGUMENT, not with its
  // empty UNIMPLEMENTED (services/request_errors.h).
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<UnreadableRequestInterceptorFactory>());
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  s->server_ = builder.BuildAndStart();
  if (!s->server_) return Status::Unavailable("cannot listen on " + o.listen);
  if (s->forwarder_) {
    // The address the others reach this instance at, now that the port is bound.
    s->store_->SetAdvertisedAddress(AdvertisedAddress(o, s->port_));
    s->forwarder_->SetSelf(s->InProcessChannel());
  }
  s->server_->GetHealthCheckService()->SetServingStatus(true);
  int interval = o.heartbeat_seconds > 0 ? o.heartbeat_seconds : 5;
  SkeletonLabServer* raw = s.get();
  s->heartbeat_ = std::thread([raw, interval] {
    std::unique_lock lock(raw->stop_mu_);
    while (!raw->stopped_) {
      raw->stop_cv_.wait_for(lock, std::chrono::seconds(interval));
      if (raw->stopped_) break;
      lock.unlock();
      for (auto& d : raw->registry_->Loaded()) d->Heartbeat();
      lock.lock();
    }
  });
  if (s->store_->shared()) {
    const auto period = std::max(o.lease / 5, std::chrono::milliseconds(20));
    s->leases_ = std::thread([raw, period] {
      std::unique_lock lock(raw->stop_mu_);
      while (!raw->stopped_) {
        raw->stop_cv_.wait_for(lock, period);
        if (raw->stopped_) break;
        lock.unlock();
        raw->registry_->RenewLeases();
        lock.lock();
      }
    });
  }
  if (auth) {
    // Calls re-read a changed auth file as they come; this thread does it
    // when none come, so that a revocation still ends the streams it should.
    auto recheck = std::max(o.auth_recheck, std::chrono::milliseconds(10));
    s->auth_reload_ = std::thread([raw, auth, recheck] {
      std::unique_lock lock(raw->stop_mu_);
      while (!raw->stopped_) {
        raw->stop_cv_.wait_for(lock, recheck);
        if (raw->stopped_) break;
        lock.unlock();
        auth->Reload();
        lock.lock();
      }
    });
  }
  Log(LogLevel::kInfo, "listening",
      {{"address", o.listen},
       {"port", std::to_string(s->port_)},
       {"store", o.store_uri.empty() ? "sqlite:" + o.data_dir : StoreUriForLog(o.store_uri)},
       {"advertise", s->forwarder_ ? AdvertisedAddress(o, s->port_) : std::string("-")},
       {"auth", o.auth_file.empty() ? "none (single user)" : o.auth_file},
       {"tls", o.tls_cert.empty()        ? "off"
               : o.tls_client_ca.empty() ? "on"
                                         : "on, client certificates required"}});
  if (!o.auth_file.empty() && o.tls_cert.empty() && !IsLoopback(o.listen))
    Log(LogLevel::kWarning, "tokens travel unencrypted: give --tls-cert and --tls-key",
        {{"address", o.listen}});
  return s;
}

std::shared_ptr<grpc::Channel> SkeletonLabServer::InProcessChannel() {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(1 << 30);
  return server_->InProcessChannel(args);
}

void SkeletonLabServer::Shutdown(int grace_seconds) {
  {
    std::lock_guard lock(stop_mu_);
    if (stopped_ || !server_) return;
  }
  // NOT_SERVING for good (HealthCheckServiceInterface::Shutdown keeps it so).
  server_->GetHealthCheckService()->SetServingStatus(false);
  server_->GetHealthCheckService()->Shutdown();
  shutting_down_ = true;
  // Wake watchers so that their streams end.
  for (auto& d : registry_->Loaded()) d->Heartbeat();
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(grace_seconds));
  registry_->FlushRows();  // after the last command: the rows commits left behind
  {
    std::lock_guard lock(stop_mu_);
    stopped_ = true;
  }
  stop_cv_.notify_all();
  if (leases_.joinable()) leases_.join();
  // Other instances take this one's documents over at once.
  registry_->ReleaseLeases();
  if (heartbeat_.joinable()) heartbeat_.join();
  if (auth_reload_.joinable()) auth_reload_.join();
  Log(LogLevel::kInfo, "stopped");
}

void SkeletonLabServer::Wait() { server_->Wait(); }

SkeletonLabServer::~SkeletonLabServer() {
  Shutdown(1);
  server_.reset();
  services_.clear();
  registry_.reset();
  store_.reset();
}

}  // namespace skeletonlab::server
