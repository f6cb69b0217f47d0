#include "skeletonlab/v1/catalog.h"

#include <google/protobuf/descriptor.pb.h>

#include <algorithm>
#include <cctype>
#include <unordered_map>

// The serialized FileDescriptorSet of proto/skeletonlab/v1/*.proto with their
// comments (protoc --include_source_info), generated at build time.
extern const unsigned char kSkeletonlabApiDescriptorSet[];
extern const unsigned long kSkeletonlabApiDescriptorSetSize;

namespace skeletonlab::v1 {
namespace {

// The .proto files again, this time with source info, so that comments can be
// looked up by a symbol's full name.
const pb::DescriptorPool& CommentPool() {
  static const pb::DescriptorPool* pool = [] {
    auto* p = new pb::DescriptorPool();
    pb::FileDescriptorSet set;
    if (set.ParseFromArray(kSkeletonlabApiDescriptorSet,
                           static_cast<int>(kSkeletonlabApiDescriptorSetSize))) {
      for (const pb::FileDescriptorProto& f : set.file()) p->BuildFile(f);
    }
    return p;
  }();
  return *pool;
}

std::string Fold(const std::string& text) {
  std::string out;
  bool space = false;
  for (char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

template <typename D>
std::string LeadingComment(const D* d) {
  if (d == nullptr) return "";
  pb::SourceLocation loc;
  if (!d->GetSourceLocation(&loc)) return "";
  return Fold(loc.leading_comments);
}

std::vector<Operation> Build() {
  std::vector<Operation> out;
  const pb::OneofDescriptor* oneof = Command::descriptor()->FindOneofByName("op");
  for (int i = 0; i < oneof->field_count(); ++i) {
    const pb::FieldDescriptor* f = oneof->field(i);
    Operation op;
    op.field = f;
    op.message = f->message_type();
    op.info = f->options().GetExtension(operation);
    op.summary = CommentOf(f);
    while (!op.summary.empty() && op.summary.back() == '.') op.summary.pop_back();
    op.description = CommentOf(op.message);
    out.push_back(std::move(op));
  }
  return out;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

pb::Message* Operation::Select(Command* command) const {
  return command->GetReflection()->MutableMessage(command, field);
}

const std::vector<Operation>& Operations() {
  static const std::vector<Operation> kOperations = Build();
  return kOperations;
}

const Operation* FindOperation(std::string_view name) {
  for (const Operation& op : Operations())
    if (op.name() == name || op.field->name() == name) return &op;
  return nullptr;
}

const Operation* OperationOf(const Command& command) {
  // By field number: every command of every batch looks its operation up.
  static const std::unordered_map<int, const Operation*> kByNumber = [] {
    std::unordered_map<int, const Operation*> m;
    for (const Operation& op : Operations()) m[op.field->number()] = &op;
    return m;
  }();
  auto it = kByNumber.find(static_cast<int>(command.op_case()));
  return it == kByNumber.end() ? nullptr : it->second;
}

const ParamInfo& ParamOf(const pb::FieldDescriptor* field) {
  return field->options().GetExtension(param);
}

std::string CommentOf(const pb::FieldDescriptor* field) {
  return LeadingComment(CommentPool().FindFieldByName(field->full_name()));
}

std::string CommentOf(const pb::Descriptor* message) {
  return LeadingComment(CommentPool().FindMessageTypeByName(message->full_name()));
}

std::string CommentOf(const pb::EnumValueDescriptor* value) {
  return LeadingComment(CommentPool().FindEnumValueByName(value->full_name()));
}

std::vector<const pb::EnumValueDescriptor*> NamedValues(const pb::EnumDescriptor* e) {
  std::vector<const pb::EnumValueDescriptor*> out;
  for (int i = 0; i < e->value_count(); ++i)
    if (e->value(i)->number() != 0) out.push_back(e->value(i));
  return out;
}

std::string ValueName(const pb::EnumValueDescriptor* value, char sep) {
  std::string out = Lower(value->name());
  std::replace(out.begin(), out.end(), '_', sep);
  return out;
}

std::vector<SkeletonFormat> Formats() {
  std::vector<SkeletonFormat> out;
  for (const pb::EnumValueDescriptor* v : NamedValues(SkeletonFormat_descriptor()))
    out.push_back(static_cast<SkeletonFormat>(v->number()));
  return out;
}

std::string FormatName(SkeletonFormat f) {
  const pb::EnumValueDescriptor* v = SkeletonFormat_descriptor()->FindValueByNumber(f);
  if (v == nullptr || !v->options().HasExtension(format)) return "unknown";
  return v->options().GetExtension(format).name();
}

SkeletonFormat FormatByName(std::string_view name) {
  for (SkeletonFormat f : Formats())
    if (FormatName(f) == name) return f;
  return SKELETON_FORMAT_UNSPECIFIED;
}

SkeletonFormat FormatFromPath(std::string_view path) {
  std::string p = Lower(path);
  for (SkeletonFormat f : Formats()) {
    const pb::EnumValueDescriptor* v = SkeletonFormat_descriptor()->FindValueByNumber(f);
    for (const std::string& ext : v->options().GetExtension(format).extensions())
      if (EndsWith(p, ext)) return f;
  }
  return SKELETON_FORMAT_UNSPECIFIED;
}

}  // namespace skeletonlab::v1
