// The operations `skeletonlab apply DOC OP` knows, derived from the operation
// descriptor (proto/skeletonlab/v1/operations.proto and options.proto): every
// field of an operation's message becomes options by its type (node ids,
// vectors, rotations, branches, enum choices, numbers, strings, flags,
// node-type sets), with the help text from the field's comment. A number whose
// (param).value_names names an enum (Node.type's "skeletonlab.v1.NodeType")
// takes the enum's names too (`--type soma`, `--type 7`); a TypeSet field
// (`protect_types`) is a list of such numbers or names, or `none`. The same table reads recipe entries for
// `run` ({"op": "move", "nodes": [3], "translation": [0, 0, 1]}), whose keys
// are the option names ("keep-inside" or "keep_inside").
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "args.h"
#include "nlohmann/json.hpp"
#include "skeletonlab/v1/catalog.h"
#include "skeletonlab/v1/operations.pb.h"

namespace skeletonlab::cli {

namespace v1 = ::skeletonlab::v1;

struct OpOption {
  OptionSpec spec;
  // Sets the option's field; `value` is the option's text ("true"/"false"
  // for flags). Throws UsageError for a malformed value.
  std::function<void(v1::Command*, const std::string& value)> set;
};

struct OpSpec {
  const v1::Operation* op = nullptr;  // the descriptor entry
  std::string name;                   // "remove-spurious"
  std::string summary;                // one line
  std::string group;                  // "node", "branch", "mesh" (skeleton-wide)
  // Runs through the progress stream (the mesh operations).
  bool long_running = false;
  std::vector<OpOption> options;
  // Fields of the message no option could be derived for (the conformance
  // test requires none).
  std::vector<std::string> unsupported;
  // Selects the operation in a Command (also when no option is given) and
  // sets the defaults that are not the proto's.
  std::function<void(v1::Command*)> init;
  // Checks the combination of given options and completes the command;
  // throws UsageError.
  std::function<void(const ParsedArgs&, v1::Command*)> validate;
};

// Numbers with names: the values of an enum (a field's (param).value_names,
// the node types of TypeSet and `select --type`), 0 included, written as
// `ValueName` does ("basal-dendrite"). Numbers without a name are valid too.
//
// A number, or a value's name (case-insensitive, '-' or '_' between words).
// Throws UsageError naming `what`.
std::uint32_t ParseNamedNumber(const std::string& s, const ::google::protobuf::EnumDescriptor* names,
                               const std::string& what);
// A comma-separated list of them ("1,axon,7").
std::vector<std::uint32_t> ParseNamedNumbers(const std::string& s,
                                             const ::google::protobuf::EnumDescriptor* names,
                                             const std::string& what);
// The value's name ("soma"), or "" for a number without one.
std::string NumberName(std::uint32_t n, const ::google::protobuf::EnumDescriptor* names);
// "0 undefined, 1 soma, 2 axon, ..." for help texts.
std::string NamedNumberList(const ::google::protobuf::EnumDescriptor* names);
// "1 soma", or "7" for a number without a name.
std::string NumberWithName(std::uint32_t n, const ::google::protobuf::EnumDescriptor* names);

// Every operation, in the descriptor's order.
const std::vector<OpSpec>& Operations();
// nullptr when unknown.
const OpSpec* FindOperation(const std::string& name);

// The option specs of an operation (for parsing and --help).
std::vector<OptionSpec> OptionSpecs(const OpSpec& op);

// Builds the command from parsed options. Throws UsageError.
v1::Command BuildCommand(const OpSpec& op, const ParsedArgs& args);
// Builds the command of one recipe entry; `where` names it in errors
// ("operation 2"). Throws UsageError.
v1::Command BuildCommandFromJson(const nlohmann::json& entry, const std::string& where,
                                 const OpSpec** op = nullptr);

// "apply DOC OP --help" text of one operation; the list of every operation.
std::string OperationHelp(const OpSpec& op);
std::string OperationList();

}  // namespace skeletonlab::cli
