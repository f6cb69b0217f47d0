// skeletonlab: the command-line client of skeletonlab-server (README, "Command line").
//
// Global options are taken from anywhere on the line; the rest goes to the
// command (commands.h), which prints its result as text or, with --json, as one
// JSON object. Exit status: 0 success, 1 refused by the server (or not
// reached), 2 usage error, 130 cancelled by Ctrl-C (which cancels the call in
// flight: a long operation commits nothing).
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "args.h"
#include "client/cpp/client.h"
#include "commands.h"
#include "output.h"

#ifndef SKELETONLAB_VERSION
#define SKELETONLAB_VERSION "unknown"
#endif

namespace skeletonlab::cli {
namespace {

struct Globals {
  client::ConnectionOptions connection = client::ConnectionOptions::FromEnvironment();
  bool json = false;
  bool help = false;
  bool version = false;
};

// Takes the global options out of `args`.
std::vector<std::string> TakeGlobals(const std::vector<std::string>& args, Globals* g) {
  static const std::vector<std::string> kValued = {"server", "token",    "user",    "tls-ca",
                                                   "tls-cert", "tls-key", "timeout", "tls-server-name"};
  std::vector<std::string> rest;
  bool command_seen = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") {
      rest.insert(rest.end(), args.begin() + static_cast<long>(i), args.end());
      break;
    }
    if (a.rfind("--", 0) != 0) {
      command_seen = true;
      rest.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    bool inline_value = false;
    if (std::size_t eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    bool valued = std::find(kValued.begin(), kValued.end(), name) != kValued.end();
    if (valued) {
      if (!inline_value) {
        if (i + 1 >= args.size()) throw UsageError("--" + name + " needs a value");
        value = args[++i];
      }
      client::ConnectionOptions& c = g->connection;
      if (name == "server") c.address = value;
      if (name == "token") c.token = value;
      if (name == "user") c.user = value;
      if (name == "tls-ca") c.tls.ca_file = value;
      if (name == "tls-cert") c.tls.cert_file = value;
      if (name == "tls-key") c.tls.key_file = value;
      if (name == "tls-server-name") c.tls.server_name = value;
      if (name == "tls-ca" || name == "tls-cert" || name == "tls-key") c.tls.enabled = true;
      if (name == "timeout") {
        double s = ParseDouble(value, "--timeout");
        if (s <= 0) throw UsageError("--timeout: must be a positive number of seconds");
        c.timeout = c.long_timeout = std::chrono::milliseconds(static_cast<long long>(s * 1000));
      }
      continue;
    }
    if (name == "json" && !inline_value) {
      g->json = true;
    } else if (name == "tls" && !inline_value) {
      g->connection.tls.enabled = true;
    } else if (name == "version" && !inline_value) {
      g->version = true;
    } else if (name == "help" && !command_seen) {
      g->help = true;
    } else {
      rest.push_back(a);
    }
  }
  return rest;
}

int Main(int argc, char** argv) {
  // Ctrl-C (and SIGTERM) is taken by a thread that cancels the call in flight;
  // the mask is set before gRPC starts its threads, so they inherit it.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);
  client::CancelToken cancel;
  std::thread([&set, &cancel] {
    int presses = 0;
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      if (++presses > 1) _exit(kExitCancelled);  // a second Ctrl-C does not wait
      cancel.Cancel();
    }
  }).detach();

  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.push_back(std::string(argv[i]) == "-h" ? "--help" : argv[i]);
  Globals g;
  std::vector<std::string> rest;
  try {
    rest = TakeGlobals(args, &g);
  } catch (const UsageError& e) {
    std::cerr << "skeletonlab: " << e.what() << "\n";
    return kExitUsage;
  }
  if (g.version) {
    std::cout << "skeletonlab " << SKELETONLAB_VERSION << "\n";
    return kExitOk;
  }
  if (!rest.empty() && rest[0] == "help") {
    rest.erase(rest.begin());
    if (rest.empty()) {
      g.help = true;
    } else {
      rest.push_back("--help");
    }
  }
  if (g.help) {
    std::cout << GeneralHelp();
    return kExitOk;
  }
  if (rest.empty()) {
    std::cerr << GeneralHelp();
    return kExitUsage;
  }
  std::size_t consumed = 0;
  const CommandSpec* cmd = FindCommand(rest, &consumed);
  if (!cmd) {
    std::string hint;
    if (rest[0] == "mesh") hint = " (mesh upload, mesh attach, mesh detach, mesh info)";
    std::cerr << "skeletonlab: unknown command '" << rest[0] << (rest[0] == "mesh" && rest.size() > 1 ? " " + rest[1] : "")
              << "'" << hint << "; skeletonlab --help lists the commands\n";
    return kExitUsage;
  }
  std::vector<std::string> cmd_args(rest.begin() + static_cast<long>(consumed), rest.end());

  Context ctx;
  ctx.address = g.connection.address;
  ctx.json = g.json;
  ctx.cancel = &cancel;
  ctx.out = &std::cout;
  ctx.err = &std::cerr;
  ctx.err_is_tty = isatty(STDERR_FILENO) != 0;
  try {
    ParsedArgs parsed;
    if (!cmd->run_raw) {
      parsed = ParseArgs(cmd_args, cmd->options, cmd->name);
      if (parsed.Has("help")) {
        std::cout << CommandHelp(*cmd);
        return kExitOk;
      }
      if (parsed.positionals.size() < cmd->min_args || parsed.positionals.size() > cmd->max_args)
        throw UsageError("usage: skeletonlab " + cmd->name + (cmd->args.empty() ? "" : " " + cmd->args) +
                         " (see skeletonlab " + cmd->name + " --help)");
    } else {
      bool help = std::find(cmd_args.begin(), cmd_args.end(), "--help") != cmd_args.end();
      if (help) {
        // Help needs no server.
        return cmd->run_raw(ctx, cmd_args);
      }
    }
    auto conn = client::Connection::Open(g.connection);
    if (!conn.ok()) throw UsageError(conn.error().message);
    client::Client client(*conn);
    ctx.client = &client;
    int rc = cmd->run_raw ? cmd->run_raw(ctx, cmd_args) : cmd->run(ctx, parsed);
    std::cout.flush();
    return rc;
  } catch (const UsageError& e) {
    std::string msg = e.what();
    std::cerr << (msg.rfind("usage:", 0) == 0 ? "" : "skeletonlab: ") << msg << "\n";
    return kExitUsage;
  }
}

}  // namespace
}  // namespace skeletonlab::cli

int main(int argc, char** argv) { return skeletonlab::cli::Main(argc, argv); }
