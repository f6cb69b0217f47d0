// The refusal of a request gRPC could not parse.
//
// gRPC's generated handlers parse a request before the service sees it. One
// that does not parse as its message (in practice: a proto3 string field that
// is not UTF-8, which a C++ client's library logs but still sends, such as a
// document name, a comment or a document id filled with other bytes) never
// reaches the service: the handler answers UNIMPLEMENTED with an empty
// message, which tells the caller nothing. This interceptor sees the request
// arrive unparsed and replaces that answer with INVALID_ARGUMENT, reason
// BAD_UTF8, naming the method and the request's text fields (the bytes are
// gone by then, so it cannot tell which of them it was, nor bytes that are
// no message at all, which only a client without a protobuf library sends),
// or BAD_REQUEST for a request type without text fields. Unary and server-streaming methods only:
// a streamed request is read by the service itself, which tells the field
// (services/file_upload.h). The wire format, and so every client, is
// unchanged.
#pragma once

#include <grpcpp/support/server_interceptor.h>

namespace skeletonlab::server {

class UnreadableRequestInterceptorFactory final
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;
};

}  // namespace skeletonlab::server
