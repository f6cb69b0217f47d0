// What the command implementations share: printing, refusals, file checks,
// revision arguments and progress on stderr. Each file of client/cli/commands/
// implements the commands of one server area and returns their table rows.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "output.h"

namespace skeletonlab::cli {

void PrintJson(Context& ctx, const Json& j);

// Reports a refusal: the message on stderr (and the error object on stdout
// with --json). Cancellation by Ctrl-C gives exit status 130.
int Refused(Context& ctx, const client::Error& e);

// UsageError unless `path` can be read.
void RequireReadable(const std::string& path);
bool IsFile(const std::string& path);

// A past revision to read (0: the current one, as in the API).
// --NAME R when given (revision 0 is the document's first), else nothing: the
// current revision.
std::optional<std::uint64_t> RevisionArg(const ParsedArgs& a, const std::string& name);

// Progress of long operations on stderr: one updating line on a terminal,
// a line per stage or tenth otherwise; with --json, one JSON object per event
// on a line of its own ({"progress": {"stage", "fraction", "message"}},
// fraction null when unknown), so that stdout keeps the one result object.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(Context& ctx) : ctx_(ctx) {}
  ~ProgressPrinter() { Done(); }

  void Update(const std::string& stage, double fraction, const std::string& message) {
    if (ctx_.json) {
      Json p{{"stage", stage}, {"message", message}};
      p["fraction"] = fraction < 0 ? Json(nullptr) : Json(fraction);
      *ctx_.err << Json{{"progress", std::move(p)}}.dump() << "\n" << std::flush;
      return;
    }
    int tenth = fraction < 0 ? -1 : static_cast<int>(fraction * 10);
    std::string pct = fraction < 0 ? "" : " " + std::to_string(static_cast<int>(fraction * 100)) + "%";
    std::string text = stage + pct + (message.empty() ? "" : "  " + message);
    if (ctx_.err_is_tty) {
      std::string line = "\r" + text;
      if (text.size() < width_) line += std::string(width_ - text.size(), ' ');
      width_ = std::max(width_, text.size());
      *ctx_.err << line << std::flush;
      open_ = true;
    } else if (stage != stage_ || tenth != tenth_) {
      *ctx_.err << "progress: " << text << "\n" << std::flush;
    }
    stage_ = stage;
    tenth_ = tenth;
  }
  void operator()(const v1::Progress& p) { Update(p.stage(), p.fraction(), p.message()); }
  void Done() {
    if (open_) *ctx_.err << "\n" << std::flush;
    open_ = false;
  }

 private:
  Context& ctx_;
  std::string stage_;
  int tenth_ = -2;
  std::size_t width_ = 0;
  bool open_ = false;
};

// Transfers report progress only when they are big enough to take a while.
client::TransferCallback TransferProgress(ProgressPrinter* p, const std::string& what,
                                          std::uint64_t size);

// The human-readable summary of an import (or extraction) `what`.
void PrintImportHuman(Context& ctx, const v1::ImportDocumentResponse& r, const std::string& what);

// A command's options with --help added.
std::vector<OptionSpec> WithHelp(std::vector<OptionSpec> options);

// The rows of the command table, by area, in the order `skeletonlab --help`
// lists them.
std::vector<CommandSpec> DocumentCommands();
std::vector<CommandSpec> MeshCommands();
std::vector<CommandSpec> EditCommands();
std::vector<CommandSpec> HistoryCommands();
std::vector<CommandSpec> CollaborationCommands();
std::vector<CommandSpec> ReviewCommands();

}  // namespace skeletonlab::cli
