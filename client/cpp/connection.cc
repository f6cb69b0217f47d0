#include "client/cpp/connection.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace skeletonlab::client {

ConnectionOptions ConnectionOptions::FromEnvironment() {
  ConnectionOptions o;
  if (const char* s = std::getenv("SKELETONLAB_SERVER"); s && *s) o.address = s;
  if (const char* t = std::getenv("SKELETONLAB_TOKEN"); t && *t) o.token = t;
  return o;
}

void CancelToken::Cancel() {
  std::lock_guard lock(mu_);
  cancelled_ = true;
  for (grpc::ClientContext* c : contexts_) c->TryCancel();
}

bool CancelToken::cancelled() const {
  std::lock_guard lock(mu_);
  return cancelled_;
}

bool CancelToken::Attach(grpc::ClientContext* context) {
  std::lock_guard lock(mu_);
  if (cancelled_) {
    context->TryCancel();
    return false;
  }
  contexts_.insert(context);
  return true;
}

void CancelToken::Detach(grpc::ClientContext* context) {
  std::lock_guard lock(mu_);
  contexts_.erase(context);
}

CancelScope::CancelScope(CancelToken* token, grpc::ClientContext* context)
    : token_(token), context_(context) {
  if (token_) live_ = token_->Attach(context_);
}

CancelScope::~CancelScope() {
  if (token_) token_->Detach(context_);
}

namespace {

Result<std::string> ReadPem(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Error::Make(grpc::StatusCode::INVALID_ARGUMENT,
                       std::string("cannot read the TLS ") + what + " file " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

Result<std::shared_ptr<Connection>> Connection::Open(const ConnectionOptions& options) {
  if (options.address.empty())
    return Error::Make(grpc::StatusCode::INVALID_ARGUMENT, "no server address");
  std::shared_ptr<grpc::ChannelCredentials> creds;
  const TlsOptions& tls = options.tls;
  bool use_tls = tls.enabled || !tls.ca_file.empty() || !tls.cert_file.empty() ||
                 !tls.key_file.empty();
  if (use_tls) {
    if (tls.cert_file.empty() != tls.key_file.empty())
      return Error::Make(grpc::StatusCode::INVALID_ARGUMENT,
                         "a TLS client certificate needs its key, and a key its certificate");
    grpc::SslCredentialsOptions ssl;
    if (!tls.ca_file.empty()) {
      Result<std::string> ca = ReadPem(tls.ca_file, "CA");
      if (!ca.ok()) return ca.error();
      ssl.pem_root_certs = *ca;
    }
    if (!tls.cert_file.empty()) {
      Result<std::string> cert = ReadPem(tls.cert_file, "certificate");
      if (!cert.ok()) return cert.error();
      Result<std::string> key = ReadPem(tls.key_file, "key");
      if (!key.ok()) return key.error();
      ssl.pem_cert_chain = *cert;
      ssl.pem_private_key = *key;
    }
    creds = grpc::SslCredentials(ssl);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(options.max_receive_bytes);
  args.SetMaxSendMessageSize(-1);
  if (options.keepalive_time.count() > 0) {
    args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, static_cast<int>(options.keepalive_time.count()));
    args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS,
                static_cast<int>(options.keepalive_timeout.count()));
    // Pings only while a call is open (an idle channel pinging would be told
    // to go away by the server's ping policy).
    args.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 0);
    args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  }
  // Reconnect quickly after a server restart (the replica has its own backoff).
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 5000);
  if (use_tls && !tls.server_name.empty())
    args.SetSslTargetNameOverride(tls.server_name);
  std::shared_ptr<grpc::Channel> channel = grpc::CreateCustomChannel(options.address, creds, args);
  if (!channel)
    return Error::Make(grpc::StatusCode::INVALID_ARGUMENT,
                       "cannot make a channel to " + options.address);
  return std::shared_ptr<Connection>(new Connection(options, std::move(channel)));
}

void Connection::Prepare(grpc::ClientContext* context, std::chrono::milliseconds default_timeout,
                         const CallOptions& call) const {
  if (!options_.token.empty()) context->AddMetadata("authorization", "Bearer " + options_.token);
  if (!options_.user.empty()) context->AddMetadata("x-skeletonlab-user", options_.user);
  std::chrono::milliseconds t = call.timeout ? *call.timeout : default_timeout;
  if (t.count() > 0) context->set_deadline(std::chrono::system_clock::now() + t);
}

bool Connection::WaitForConnected(std::chrono::milliseconds timeout) const {
  return channel_->WaitForConnected(std::chrono::system_clock::now() + timeout);
}

}  // namespace skeletonlab::client
