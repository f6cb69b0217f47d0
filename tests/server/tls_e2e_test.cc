// TLS end to end: the real server with --tls-cert/--tls-key (and
// --tls-client-ca), reached by clients that trust its CA, that do not, that
// speak plaintext, and that present a client certificate from the right CA,
// from another CA, or none. TLS options that do not go together stop the
// server at start.
#include <gtest/gtest.h>

#include "security_test_util.h"

namespace skeletonlab::testing {
namespace {

class TlsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    certs_ = MakeTestCerts(dir_.path());
    ASSERT_FALSE(certs_.ca_cert.empty());
  }
  ChannelOptions Trusting() const { return {true, certs_.ca_cert, "", ""}; }

  // A call that needs the server: OK, or the failure's code.
  static grpc::StatusCode List(const std::shared_ptr<grpc::Channel>& channel,
                               const std::string& token = {}) {
    auto stub = v1::DocumentService::NewStub(channel);
    v1::ListDocumentsRequest req;
    v1::ListDocumentsResponse resp;
    auto ctx = WithToken(token);
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    return stub->ListDocuments(ctx.get(), req, &resp).error_code();
  }

  TempDir dir_;
  TestCerts certs_;
};

TEST_F(TlsTest, ServerCertificateOnly) {
  ServerProcess server(
      dir_.path(), {"--tls-cert", certs_.server_cert, "--tls-key", certs_.server_key}, Trusting());
  EXPECT_EQ(Health(server.channel()), "SERVING");
  EXPECT_EQ(List(server.channel()), grpc::StatusCode::OK);
  // A client certificate is not asked for, and does no harm.
  ChannelOptions with_cert = Trusting();
  with_cert.client_cert = certs_.client_cert;
  with_cert.client_key = certs_.client_key;
  EXPECT_EQ(List(MakeChannel(server.port(), with_cert)), grpc::StatusCode::OK);
  // Plaintext to a TLS port fails; so does a client that does not trust the CA.
  EXPECT_EQ(List(MakeChannel(server.port())), grpc::StatusCode::UNAVAILABLE);
  ChannelOptions wrong_ca = Trusting();
  wrong_ca.ca_cert = certs_.stranger_cert;  // a certificate that signed nothing here
  EXPECT_EQ(List(MakeChannel(server.port(), wrong_ca)), grpc::StatusCode::UNAVAILABLE);
  // Still serving after the failed handshakes.
  EXPECT_EQ(List(server.NewChannel()), grpc::StatusCode::OK);
}

TEST_F(TlsTest, ClientCertificatesRequired) {
  ChannelOptions client = Trusting();
  client.client_cert = certs_.client_cert;
  client.client_key = certs_.client_key;
  ServerProcess server(dir_.path(),
                       {"--tls-cert", certs_.server_cert, "--tls-key", certs_.server_key,
                        "--tls-client-ca", certs_.ca_cert},
                       client);
  EXPECT_EQ(Health(server.channel()), "SERVING");
  EXPECT_EQ(List(server.channel()), grpc::StatusCode::OK);
  // No client certificate, or one from another CA: no connection.
  EXPECT_EQ(List(MakeChannel(server.port(), Trusting())), grpc::StatusCode::UNAVAILABLE);
  ChannelOptions stranger = Trusting();
  stranger.client_cert = certs_.stranger_cert;
  stranger.client_key = certs_.stranger_key;
  EXPECT_EQ(List(MakeChannel(server.port(), stranger)), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(List(MakeChannel(server.port())), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(List(server.NewChannel()), grpc::StatusCode::OK);
}

TEST_F(TlsTest, TokensOverTls) {
  std::string users = dir_.path() + "/users";
  std::string token = AddUserToken(users, "alice");
  ServerProcess server(
      dir_.path(),
      {"--tls-cert", certs_.server_cert, "--tls-key", certs_.server_key, "--auth-file", users},
      Trusting());
  EXPECT_EQ(List(server.channel(), token), grpc::StatusCode::OK);
  EXPECT_EQ(List(server.channel()), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(List(server.channel(), token + "x"), grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(TlsTest, OptionsThatDoNotGoTogetherStopTheStart) {
  server::SetLogLevel(server::LogLevel::kWarning);
  auto start = [&](const std::string& cert, const std::string& key, const std::string& ca) {
    server::ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.data_dir = dir_.path() + "/data";
    o.tls_cert = cert;
    o.tls_key = key;
    o.tls_client_ca = ca;
    auto s = server::SkeletonLabServer::Start(o);
    return s.ok() ? skeletonlab::StatusCode::kOk : s.status().code();
  };
  using skeletonlab::StatusCode;
  EXPECT_EQ(start(certs_.server_cert, "", ""), StatusCode::kInvalidArgument);
  EXPECT_EQ(start("", certs_.server_key, ""), StatusCode::kInvalidArgument);
  EXPECT_EQ(start("", "", certs_.ca_cert), StatusCode::kInvalidArgument);
  EXPECT_EQ(start(dir_.path() + "/absent.pem", certs_.server_key, ""),
            StatusCode::kInvalidArgument);
  WriteFileText(dir_.path() + "/not-pem", "hello\n");
  EXPECT_EQ(start(dir_.path() + "/not-pem", certs_.server_key, ""), StatusCode::kInvalidArgument);
  EXPECT_EQ(start(certs_.server_cert, certs_.server_key, dir_.path() + "/not-pem"),
            StatusCode::kInvalidArgument);
  // A key that does not belong to the certificate.
  EXPECT_EQ(start(certs_.server_cert, certs_.client_key, ""), StatusCode::kInvalidArgument);
  EXPECT_EQ(start(certs_.server_cert, certs_.server_key, certs_.ca_cert), StatusCode::kOk);
}

}  // namespace
}  // namespace skeletonlab::testing
