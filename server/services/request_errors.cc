#include "services/request_errors.h"

#include <google/protobuf/descriptor.h>

#include <string>
#include <vector>

#include "convert/convert.h"

namespace skeletonlab::server {
namespace {

namespace pb = ::google::protobuf;
using grpc::experimental::InterceptionHookPoints;

// The paths of the string fields of `type` ("id", "header.name"), a few levels
// deep, at most `max` of them.
void TextFields(const pb::Descriptor& type, const std::string& prefix, int depth,
                std::size_t max, std::vector<std::string>* out) {
  for (int i = 0; i < type.field_count() && out->size() < max; ++i) {
    const pb::FieldDescriptor* f = type.field(i);
    if (f->type() == pb::FieldDescriptor::TYPE_STRING) {
      out->push_back(prefix + f->name());
    } else if (f->type() == pb::FieldDescriptor::TYPE_MESSAGE && depth < 3) {
      TextFields(*f->message_type(), prefix + f->name() + ".", depth + 1, max, out);
    }
  }
}

// The refusal for an unparsed request of `method` ("/pkg.Service/Method").
grpc::Status Refusal(const std::string& method) {
  std::string name = method;  // "pkg.Service.Method", as the descriptor pool names it
  if (!name.empty() && name[0] == '/') name.erase(0, 1);
  const std::size_t slash = name.find('/');
  if (slash != std::string::npos) name[slash] = '.';
  const std::string short_name = slash == std::string::npos ? name : name.substr(slash + 1);
  const pb::MethodDescriptor* m = pb::DescriptorPool::generated_pool()->FindMethodByName(name);
  std::vector<std::string> fields;
  if (m != nullptr) TextFields(*m->input_type(), "", 0, 8, &fields);
  if (fields.empty())
    return ToGrpc(Status::InvalidArgument("the " + short_name +
                                          " request could not be read: it is not a valid " +
                                          (m != nullptr ? m->input_type()->name() : "message") +
                                          "; nothing was done")
                      .WithReason("BAD_REQUEST"));
  // From a protobuf library the only cause: a text field that is not UTF-8.
  // Bytes from elsewhere may also just be broken, which the message admits.
  std::string list;
  for (const std::string& f : fields) list += (list.empty() ? "" : ", ") + f;
  return ToGrpc(Status::InvalidArgument("the " + short_name +
                                        " request could not be read: a text field (" + list +
                                        ") is not valid UTF-8, or the bytes are not a " +
                                        m->input_type()->name() + "; nothing was done")
                    .WithReason("BAD_UTF8"));
}

class UnreadableRequestInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit UnreadableRequestInterceptor(grpc::experimental::ServerRpcInfo* info)
      : method_(info->method()) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    // A unary or server-streaming request that did not parse arrives as no
    // message at all.
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE) &&
        methods->GetRecvMessage() == nullptr)
      unreadable_ = true;
    if (unreadable_ && methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      grpc::Status st = methods->GetSendStatus();
      // gRPC's own answer for such a request; any other is the service's.
      if (st.error_code() == grpc::StatusCode::UNIMPLEMENTED && st.error_message().empty())
        methods->ModifySendStatus(Refusal(method_));
    }
    methods->Proceed();
  }

 private:
  const std::string method_;
  bool unreadable_ = false;
};

}  // namespace

grpc::experimental::Interceptor* UnreadableRequestInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  using Type = grpc::experimental::ServerRpcInfo::Type;
  if (info->type() != Type::UNARY && info->type() != Type::SERVER_STREAMING) return nullptr;
  return new UnreadableRequestInterceptor(info);
}

}  // namespace skeletonlab::server
