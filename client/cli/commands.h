// The table of skeletonlab's commands (README, "Command line"): name,
// arguments, options, help and the function that runs it.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "args.h"
#include "client/cpp/client.h"

namespace skeletonlab::cli {

// Exit statuses.
constexpr int kExitOk = 0;
constexpr int kExitRefused = 1;  // the server refused (or could not be reached)
constexpr int kExitUsage = 2;    // bad command line, recipe or local file
constexpr int kExitCancelled = 130;  // Ctrl-C

struct Context {
  client::Client* client = nullptr;
  std::string address;
  bool json = false;
  client::CancelToken* cancel = nullptr;
  std::ostream* out = nullptr;
  std::ostream* err = nullptr;
  bool err_is_tty = false;
  // Set while a call runs whose cancellation is guaranteed to commit nothing
  // (the progress streams); other calls may have taken effect when cancelled.
  bool cancel_commits_nothing = false;

  client::CallOptions Call() const {
    client::CallOptions c;
    c.cancel = cancel;
    return c;
  }
};

struct CommandSpec {
  std::string name;      // "apply", "mesh upload"
  std::string args;      // "DOC OP [options]"
  std::string summary;   // one line
  std::string details;   // more help, may be empty
  std::vector<OptionSpec> options;
  std::size_t min_args = 0;
  std::size_t max_args = 0;
  // Runs the command; returns the exit status. Throws UsageError.
  std::function<int(Context&, const ParsedArgs&)> run;
  // Parses its own arguments (apply): gets the raw arguments.
  std::function<int(Context&, const std::vector<std::string>&)> run_raw;
};

const std::vector<CommandSpec>& Commands();
// Finds "mesh upload" from {"mesh", "upload", ...}; sets *consumed to the
// number of words used. nullptr when unknown.
const CommandSpec* FindCommand(const std::vector<std::string>& words, std::size_t* consumed);

std::string CommandHelp(const CommandSpec& c);
std::string GeneralHelp();

}  // namespace skeletonlab::cli
