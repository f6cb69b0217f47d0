// Helpers for server tests: a server on a fresh data directory, stubs with a
// user name, and status-detail decoding (API skeletons: testing/chain_proto.h).
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "server.h"
#include "skeletonlab/v1/collaboration.grpc.pb.h"
#include "skeletonlab/v1/documents.grpc.pb.h"
#include "skeletonlab/v1/editing.grpc.pb.h"
#include "skeletonlab/v1/errors.pb.h"
#include "skeletonlab/v1/history.grpc.pb.h"
#include "skeletonlab/v1/meshes.grpc.pb.h"
#include "testing/chain_proto.h"  // ChainProto

namespace skeletonlab::testing {

namespace v1 = ::skeletonlab::v1;

// A fresh, empty directory under the system's temporary directory, removed
// when the object goes.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A server on a fresh data directory (or a given one) with in-process stubs.
class TestServer {
 public:
  explicit TestServer(std::string data_dir = {});
  ~TestServer();
  // Stops the server (the data directory stays) and starts it again on it.
  void Restart();
  server::SkeletonLabServer& server() { return *server_; }
  const std::string& data_dir() const { return data_dir_; }

  std::shared_ptr<grpc::Channel> channel() { return channel_; }
  std::unique_ptr<v1::DocumentService::Stub> documents() {
    return v1::DocumentService::NewStub(channel_);
  }
  std::unique_ptr<v1::EditService::Stub> edits() { return v1::EditService::NewStub(channel_); }
  std::unique_ptr<v1::HistoryService::Stub> history() {
    return v1::HistoryService::NewStub(channel_);
  }
  std::unique_ptr<v1::CollaborationService::Stub> collaboration() {
    return v1::CollaborationService::NewStub(channel_);
  }
  std::unique_ptr<v1::MeshService::Stub> meshes() { return v1::MeshService::NewStub(channel_); }

 private:
  std::unique_ptr<TempDir> owned_dir_;
  std::string data_dir_;
  std::unique_ptr<server::SkeletonLabServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
};

// A client context that calls as `user` (x-skeletonlab-user).
std::unique_ptr<grpc::ClientContext> As(const std::string& user);

// The SkeletonErrorDetail of a refusal (empty when there is none).
v1::SkeletonErrorDetail DetailOf(const grpc::Status& st);

}  // namespace skeletonlab::testing
