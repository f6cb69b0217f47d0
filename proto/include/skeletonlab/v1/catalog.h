// The operation descriptor, read: every operation of `Command` with its
// options (options.proto), the comments of the .proto files (help texts), and
// the skeleton formats. The server, the CLI and the desktop take operation
// names, groups, flags, parameters and format names from here; none of them
// keeps its own table. (The Python package reads the same descriptors.)
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/v1/documents.pb.h"
#include "skeletonlab/v1/operations.pb.h"
#include "skeletonlab/v1/options.pb.h"

namespace skeletonlab::v1 {

namespace pb = ::google::protobuf;

// One operation: a field of the `Command.op` oneof.
struct Operation {
  const pb::FieldDescriptor* field = nullptr;  // on Command ("remove_spurious")
  const pb::Descriptor* message = nullptr;     // its message (RemoveSpuriousOp)
  OperationInfo info;                          // the field's (operation) option
  std::string summary;      // the oneof field's comment: one line, no final period
  std::string description;  // the message's comment
  const std::string& name() const { return info.name(); }  // "remove-spurious"
  // The operation's message inside `command` (selected, defaults kept).
  pb::Message* Select(Command* command) const;
};

// Every operation, in declaration order (node, branch, skeleton-wide).
const std::vector<Operation>& Operations();
// By kebab-case name ("remove-spurious") or field name ("remove_spurious");
// nullptr when unknown.
const Operation* FindOperation(std::string_view name);
// The operation set in `command`; nullptr when none is.
const Operation* OperationOf(const Command& command);

// A field's (param) option (defaults when it has none).
const ParamInfo& ParamOf(const pb::FieldDescriptor* field);
// The leading comment of a field, message or enum value with its lines joined
// by single spaces ("" when it has none).
std::string CommentOf(const pb::FieldDescriptor* field);
std::string CommentOf(const pb::Descriptor* message);
std::string CommentOf(const pb::EnumValueDescriptor* value);

// The values of an enum a client offers: every value but the UNSPECIFIED one
// (number 0), in declaration order.
std::vector<const pb::EnumValueDescriptor*> NamedValues(const pb::EnumDescriptor* e);
// A value's name as clients write it: lower case, words joined by `sep`
// ("keep-a" for KEEP_A with '-').
std::string ValueName(const pb::EnumValueDescriptor* value, char sep = '-');
// Skeleton formats, in declaration order (without UNSPECIFIED).
std::vector<SkeletonFormat> Formats();
// "swc"; "unknown" for UNSPECIFIED or a value without a name.
std::string FormatName(SkeletonFormat format);
// SKELETON_FORMAT_UNSPECIFIED when no format has that name.
SkeletonFormat FormatByName(std::string_view name);
// By the file name's ending, case-insensitive; UNSPECIFIED when none matches.
SkeletonFormat FormatFromPath(std::string_view path);

}  // namespace skeletonlab::v1
