// The operations `skeletonlab apply DOC OP` knows, derived from the operation
// descriptor (proto/skeletonlab/v1/operations.proto and options.proto): every
// field of an operation's message becomes options by its type (node ids,
// vectors, rotations, branches, enum choices, numbers, flags), with the help
// text from the field's comment. The same table reads recipe entries for
// `run` ({"op": "move", "nodes": [3], "translation": [0, 0, 1]}), whose keys
// are the option names ("keep-inside" or "keep_inside").
#pragma once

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
