#include "commands.h"

#include <algorithm>

#include "commands/common.h"

namespace skeletonlab::cli {
namespace {

using client::Error;

int RunHealth(Context& ctx, const ParsedArgs& a) {
  auto r = ctx.client->CheckHealth(a.Find("service").value_or(""), ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  std::string status = client::HealthStatusName(*r);
  if (ctx.json)
    PrintJson(ctx, Json{{"status", status}, {"server", ctx.address}});
  else
    *ctx.out << ctx.address << ": " << status << "\n";
  return *r == client::HealthStatus::kServing ? kExitOk : kExitRefused;
}

std::vector<CommandSpec> MakeCommands() {
  std::vector<CommandSpec> c;
  for (auto part : {DocumentCommands, MeshCommands, EditCommands, HistoryCommands,
                    CollaborationCommands, ReviewCommands})
    for (CommandSpec& s : part()) c.push_back(std::move(s));
  c.push_back({"health", "", "the server's health (grpc.health.v1): SERVING or NOT_SERVING", "",
               WithHelp({{"service", "NAME", "a service's health (default: the server's)"}}), 0, 0,
               RunHealth, nullptr});
  return c;
}

}  // namespace

const std::vector<CommandSpec>& Commands() {
  static const std::vector<CommandSpec> kCommands = MakeCommands();
  return kCommands;
}

const CommandSpec* FindCommand(const std::vector<std::string>& words, std::size_t* consumed) {
  if (words.empty()) return nullptr;
  if (words.size() >= 2) {
    std::string two = words[0] + " " + words[1];
    for (const CommandSpec& c : Commands())
      if (c.name == two) {
        *consumed = 2;
        return &c;
      }
  }
  for (const CommandSpec& c : Commands())
    if (c.name == words[0]) {
      *consumed = 1;
      return &c;
    }
  return nullptr;
}

std::string CommandHelp(const CommandSpec& c) {
  std::string out = "usage: skeletonlab " + c.name + (c.args.empty() ? "" : " " + c.args) +
                    (c.options.size() > 1 ? " [options]" : "") + "\n\n" + c.summary + ".\n";
  if (!c.details.empty()) out += "\n" + c.details + "\n";
  if (!c.options.empty()) out += "\noptions:\n" + FormatOptions(c.options);
  return out;
}

std::string GeneralHelp() {
  std::string out =
      "usage: skeletonlab [global options] COMMAND [arguments] [options]\n\n"
      "The command-line client of skeletonlab-server: import, inspect, edit and watch\n"
      "curve-skeleton documents. Documents are named by their id (skeletonlab list).\n\n"
      "commands:\n";
  std::size_t width = 0;
  for (const CommandSpec& c : Commands()) width = std::max(width, c.name.size());
  for (const CommandSpec& c : Commands())
    out += "  " + c.name + std::string(width + 2 - c.name.size(), ' ') + c.summary + "\n";
  out +=
      "\nglobal options (anywhere on the line):\n"
      "  --server ADDR     host:port or unix:PATH (default $SKELETONLAB_SERVER, else 127.0.0.1:50051)\n"
      "  --token T         access token (default $SKELETONLAB_TOKEN)\n"
      "  --user NAME       act as NAME on a server without authentication\n"
      "  --json            print one JSON object on stdout (watch: one per line)\n"
      "  --tls             use TLS with the system's root certificates\n"
      "  --tls-ca FILE     use TLS, trusting the CA certificates in FILE (PEM)\n"
      "  --tls-cert FILE   client certificate (PEM) for mutual TLS, with --tls-key\n"
      "  --tls-key FILE    its private key (PEM)\n"
      "  --tls-server-name NAME  the name in the server's certificate, when it is not\n"
      "                    the address's host\n"
      "  --timeout S       deadline of each call in seconds (default 30; 3600 for long operations)\n"
      "  --help            help (skeletonlab COMMAND --help for a command)\n"
      "  --version         the client's version\n"
      "\nexit status: 0 success, 1 the server refused (code and message on stderr) or could\n"
      "not be reached, 2 usage error (bad command line, recipe or local file), 130 cancelled\n"
      "by Ctrl-C.\n";
  return out;
}

}  // namespace skeletonlab::cli
