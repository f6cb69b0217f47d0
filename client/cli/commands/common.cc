#include "commands/common.h"

#include <algorithm>
#include <fstream>

namespace skeletonlab::cli {

using client::Error;

void PrintJson(Context& ctx, const Json& j) { *ctx.out << j.dump(2) << std::endl; }

// Reports a refusal: the message on stderr (and the error object on stdout
// with --json). Cancellation by Ctrl-C gives exit status 130.
int Refused(Context& ctx, const Error& e) {
  if (e.code == grpc::StatusCode::CANCELLED && ctx.cancel && ctx.cancel->cancelled()) {
    *ctx.err << (ctx.cancel_commits_nothing
                     ? "cancelled; nothing was committed\n"
                     : "cancelled; the server may have completed the call before it heard "
                       "(check with skeletonlab log DOC)\n");
    return kExitCancelled;
  }
  if (ctx.json) PrintJson(ctx, ErrorJson(e));
  *ctx.err << ErrorText(e, ctx.address);
  return kExitRefused;
}

void RequireReadable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read " + path + ": no such file, or not readable");
}

bool IsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return static_cast<bool>(in);
}

// A past revision to read (0: the current one, as in the API).
// --NAME R when given (revision 0 is the document's first), else nothing: the
// current revision.
std::optional<std::uint64_t> RevisionArg(const ParsedArgs& a, const std::string& name) {
  if (!a.Has(name)) return std::nullopt;
  return ParseUint(a.Get(name), "--" + name);
}

// Transfers report progress only when they are big enough to take a while.
client::TransferCallback TransferProgress(ProgressPrinter* p, const std::string& what,
                                          std::uint64_t size) {
  if (size < (16u << 20)) return {};
  return [p, what](std::uint64_t done, std::uint64_t total) {
    p->Update(what, total ? static_cast<double>(done) / static_cast<double>(total) : -1, "");
  };
}

void PrintImportHuman(Context& ctx, const v1::ImportDocumentResponse& r, const std::string& what) {
  const v1::Document& d = r.document();
  *ctx.out << what << " document " << d.id() << " \"" << d.name() << "\" at revision "
           << d.revision() << ": " << Plural(d.nodes(), "node", "nodes") << ", "
           << Plural(d.links(), "link", "links") << ", "
           << Plural(d.components(), "component", "components") << "\n";
  if (r.report().format() != v1::SKELETON_FORMAT_UNSPECIFIED)
    *ctx.out << "format: " << FormatName(r.report().format()) << "\n";
  if (!d.mesh().empty()) *ctx.out << "mesh: " << d.mesh() << "\n";
  for (const v1::ImportRepair& rep : r.report().repairs()) {
    *ctx.out << "repaired: " << rep.kind() << " x" << rep.count() << ": " << rep.message();
    if (rep.lines_size()) {
      *ctx.out << " (line";
      *ctx.out << (rep.lines_size() > 1 ? "s " : " ");
      for (int i = 0; i < rep.lines_size() && i < 10; ++i)
        *ctx.out << (i ? ", " : "") << rep.lines(i);
      if (rep.lines_size() > 10) *ctx.out << ", ...";
      *ctx.out << ")";
    }
    *ctx.out << "\n";
  }
}

std::vector<OptionSpec> WithHelp(std::vector<OptionSpec> options) {
  options.push_back({"help", "", "this text"});
  return options;
}

}  // namespace skeletonlab::cli
