#include "convert/text.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/wire_format_lite.h>

#include <cstdint>
#include <map>
#include <vector>

#include "skeletonlab/text/utf8.h"

namespace skeletonlab::server {
namespace {

namespace pb = ::google::protobuf;
using pb::internal::WireFormatLite;

// " (byte 4 is 0xE9": where `text` stops being UTF-8, unclosed so that the
// caller can add to it. REQUIRES: it does stop.
std::string WhereInvalid(std::string_view text) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const std::size_t at = FindInvalidUtf8(text);
  const auto b = static_cast<unsigned char>(text[at]);
  return " (byte " + std::to_string(at + 1) + " is 0x" + kHex[b >> 4] + kHex[b & 15];
}

// What people call the text fields a client fills in, by full field name;
// other fields are named by their name.
std::string Described(const pb::FieldDescriptor& field) {
  static const std::map<std::string, std::string, std::less<>> kNames = {
      {"skeletonlab.v1.CreateDocumentRequest.name", "the document name"},
      {"skeletonlab.v1.RenameDocumentRequest.name", "the document name"},
      {"skeletonlab.v1.ImportHeader.name", "the document name"},
      {"skeletonlab.v1.ExtractSkeletonRequest.name", "the document name"},
      {"skeletonlab.v1.ImportHeader.file_name", "the file name"},
      {"skeletonlab.v1.MeshHeader.file_name", "the mesh file name"},
      {"skeletonlab.v1.AddCommentRequest.text", "the comment text"},
      {"skeletonlab.v1.EditCommentRequest.text", "the comment text"},
      {"skeletonlab.v1.ShareDocumentRequest.user", "the user name"},
  };
  auto it = kNames.find(field.full_name());
  if (it != kNames.end()) return it->second;
  return "the text field " + field.name();
}

struct BadField {
  std::string path;                       // from the outermost message
  const pb::FieldDescriptor* field = nullptr;
  std::string value;                      // the field's bytes
};

// The first string field of `m` (or of a message it holds, up to `depth`
// levels) that is not UTF-8, in field order.
bool FindBad(const pb::Message& m, int depth, BadField* bad) {
  const pb::Reflection* r = m.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const pb::FieldDescriptor* f : fields) {
    const int n = f->is_repeated() ? r->FieldSize(m, f) : 1;
    for (int i = 0; i < n; ++i) {
      std::string at = f->is_repeated() ? f->name() + "[" + std::to_string(i) + "]" : f->name();
      if (f->type() == pb::FieldDescriptor::TYPE_STRING) {
        std::string scratch;
        const std::string& v = f->is_repeated() ? r->GetRepeatedStringReference(m, f, i, &scratch)
                                                : r->GetStringReference(m, f, &scratch);
        if (!IsValidUtf8(v)) {
          bad->path = std::move(at);
          bad->field = f;
          bad->value = v;
          return true;
        }
      } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE && depth < 32) {
        const pb::Message& inner =
            f->is_repeated() ? r->GetRepeatedMessage(m, f, i) : r->GetMessage(m, f);
        if (FindBad(inner, depth + 1, bad)) {
          bad->path = at + "." + bad->path;
          return true;
        }
      }
    }
  }
  return false;
}

// Copies the serialized message `wire` of `type` into `*out` with the bytes
// of every string field, at any depth, escaped as ShownText does; other
// fields are copied as they are. False when the bytes are broken.
bool EscapeWireStrings(const pb::Descriptor& type, std::string_view wire, int depth,
                       std::string* out) {
  if (wire.size() > static_cast<std::size_t>(INT32_MAX)) return false;
  pb::io::CodedInputStream in(reinterpret_cast<const std::uint8_t*>(wire.data()),
                              static_cast<int>(wire.size()));
  pb::io::StringOutputStream sink(out);
  pb::io::CodedOutputStream o(&sink);
  for (;;) {
    const std::uint32_t tag = in.ReadTag();
    if (tag == 0) return in.CurrentPosition() == static_cast<int>(wire.size());
    const pb::FieldDescriptor* f = type.FindFieldByNumber(WireFormatLite::GetTagFieldNumber(tag));
    const bool text = f != nullptr && f->type() == pb::FieldDescriptor::TYPE_STRING;
    const bool inner = f != nullptr && f->type() == pb::FieldDescriptor::TYPE_MESSAGE;
    if ((!text && !inner) ||
        WireFormatLite::GetTagWireType(tag) != WireFormatLite::WIRETYPE_LENGTH_DELIMITED) {
      if (!WireFormatLite::SkipField(&in, tag, &o)) return false;
      continue;
    }
    std::uint32_t length;
    std::string bytes;
    if (!in.ReadVarint32(&length) || length > static_cast<std::uint32_t>(INT32_MAX) ||
        !in.ReadString(&bytes, static_cast<int>(length)))
      return false;
    std::string value;
    if (text) {
      value = EscapeInvalidUtf8(bytes);
    } else if (depth >= 32 || !EscapeWireStrings(*f->message_type(), bytes, depth + 1, &value)) {
      return false;
    }
    o.WriteTag(tag);
    o.WriteVarint32(static_cast<std::uint32_t>(value.size()));
    o.WriteString(value);
  }
}

}  // namespace

bool ParseStored(std::string_view blob, pb::Message* out) {
  if (blob.size() <= static_cast<std::size_t>(INT32_MAX) &&
      out->ParseFromArray(blob.data(), static_cast<int>(blob.size())))
    return true;
  std::string escaped;
  if (!EscapeWireStrings(*out->GetDescriptor(), blob, 0, &escaped)) return false;
  return out->ParseFromString(escaped);
}

Status CheckText(std::string_view text, std::string_view what) {
  if (IsValidUtf8(text)) return Status::Ok();
  return Status::InvalidArgument(std::string(what) + " is not valid UTF-8" + WhereInvalid(text) +
                                 ")")
      .WithReason("BAD_UTF8");
}

std::string ShownText(std::string_view stored) { return EscapeInvalidUtf8(stored); }

void EscapeTextFields(pb::Message* message) {
  const pb::Reflection* r = message->GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  r->ListFields(*message, &fields);
  for (const pb::FieldDescriptor* f : fields) {
    if (f->type() == pb::FieldDescriptor::TYPE_STRING) {
      if (f->is_repeated()) {
        for (int i = 0; i < r->FieldSize(*message, f); ++i) {
          std::string s = r->GetRepeatedString(*message, f, i);
          if (!IsValidUtf8(s)) r->SetRepeatedString(message, f, i, EscapeInvalidUtf8(s));
        }
      } else {
        std::string s = r->GetString(*message, f);
        if (!IsValidUtf8(s)) r->SetString(message, f, EscapeInvalidUtf8(s));
      }
    } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int i = 0; i < r->FieldSize(*message, f); ++i)
          EscapeTextFields(r->MutableRepeatedMessage(message, f, i));
      } else {
        EscapeTextFields(r->MutableMessage(message, f));
      }
    }
  }
}

std::string FindInvalidUtf8Field(const pb::Message& message) {
  BadField bad;
  return FindBad(message, 0, &bad) ? bad.path : std::string();
}

Status UnreadableMessage(const pb::Message& partial, std::string_view nothing) {
  BadField bad;
  if (FindBad(partial, 0, &bad))
    return Status::InvalidArgument(Described(*bad.field) + " is not valid UTF-8" +
                                   WhereInvalid(bad.value) + "; " +
                                   bad.field->containing_type()->name() + "." + bad.field->name() +
                                   "); " + std::string(nothing))
        .WithReason("BAD_UTF8");
  return Status::InvalidArgument("a message of the stream is not a valid " +
                                 partial.GetDescriptor()->name() + "; " + std::string(nothing))
      .WithReason("BAD_REQUEST");
}

}  // namespace skeletonlab::server
