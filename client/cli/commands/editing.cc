// Editing commands: apply one operation, run a recipe, undo and redo.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

#include "commands/common.h"
#include "operations.h"

namespace skeletonlab::cli {
namespace {

using client::Error;
using client::Result;

const std::vector<OptionSpec>& BatchOptions() {
  static const std::vector<OptionSpec> kOptions = {
      {"expect-revision", "R", "refuse (ABORTED) unless the document is at revision R"},
      {"dry-run", "", "compute the effect without committing it"},
      {"request-id", "ID", "a retry with the same id returns the first result"},
      {"merge-key", "K", "consecutive edits with the same key are one undo step"},
  };
  return kOptions;
}

void SetBatchOptions(const ParsedArgs& a, v1::ApplyCommandsRequest* req) {
  if (a.Has("expect-revision"))
    req->set_expected_revision(ParseUint(a.Get("expect-revision"), "--expect-revision"));
  if (a.Has("dry-run")) req->set_validate_only(ParseBool(a.Get("dry-run"), "--dry-run"));
  if (a.Has("request-id")) req->set_request_id(a.Get("request-id"));
  if (a.Has("merge-key")) req->set_merge_key(a.Get("merge-key"));
}

int SendBatch(Context& ctx, const v1::ApplyCommandsRequest& req, bool long_running, bool single) {
  ProgressPrinter progress(ctx);
  ctx.cancel_commits_nothing = long_running;
  Result<v1::ApplyCommandsResponse> r =
      long_running ? ctx.client->ApplyCommandsWithProgress(
                         req, [&](const v1::Progress& p) { progress(p); }, ctx.Call())
                   : ctx.client->ApplyCommands(req, ctx.Call());
  progress.Done();
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j{{"document", req.document()}, {"revision", r->revision()}, {"committed", r->committed()}};
    // A dry run says which revision committing it now would make (null when
    // it would change nothing).
    if (req.validate_only())
      j["would_be_revision"] =
          r->would_be_revision() ? Json(r->would_be_revision()) : Json(nullptr);
    AddDeltaJson(r->delta(), &j);
    if (single && r->reports_size() == 1) j["report"] = ReportJson(r->reports(0));
    Json reports = Json::array();
    // The nodes kept because locked or protected, of every report, once each.
    Json kept = Json::array();
    std::set<std::uint64_t> seen;
    for (const v1::OpReport& rep : r->reports()) {
      reports.push_back(ReportJson(rep));
      for (std::uint64_t id : rep.kept())
        if (seen.insert(id).second) kept.push_back(id);
    }
    j["reports"] = std::move(reports);
    j["kept"] = std::move(kept);
    PrintJson(ctx, j);
    return kExitOk;
  }
  if (req.validate_only())
    *ctx.out << "dry run, nothing committed (the document stays at revision " << r->revision()
             << (r->would_be_revision() == 0 ? std::string("; committing would change nothing")
                                             : "; committing would make revision " +
                                                   std::to_string(r->would_be_revision()))
             << "): ";
  else if (!r->committed())
    *ctx.out << "nothing changed (revision " << r->revision() << "): ";
  else
    *ctx.out << "revision " << r->revision() << ": ";
  *ctx.out << DeltaSummary(r->delta()) << "\n";
  for (const v1::OpReport& rep : r->reports()) {
    if (!rep.summary().empty()) *ctx.out << rep.op() << ": " << rep.summary() << "\n";
    for (const v1::NamedValue& v : rep.values())
      *ctx.out << "  " << v.name() << " = " << FormatNumber(v.value()) << "\n";
    if (rep.nodes_size())
      *ctx.out << "  nodes: "
               << IdList(std::vector<std::uint64_t>(rep.nodes().begin(), rep.nodes().end()), 30)
               << "\n";
    if (rep.branches_size()) {
      *ctx.out << "  branches:";
      int n = 0;
      for (const v1::Link& l : rep.branches()) {
        if (n++ == 30) {
          *ctx.out << " ...";
          break;
        }
        *ctx.out << " " << l.a() << "-" << l.b();
      }
      *ctx.out << "\n";
    }
    if (rep.kept_size())
      *ctx.out << "  kept " << Plural(rep.kept_size(), "node", "nodes")
               << " as " << (rep.kept_size() == 1 ? "it was" : "they were")
               << " (locked or of a protected type): "
               << IdList(std::vector<std::uint64_t>(rep.kept().begin(), rep.kept().end()), 30)
               << "\n";
  }
  return kExitOk;
}

int RunApply(Context& ctx, const std::vector<std::string>& raw) {
  // apply [--help] | apply DOC OP [options]
  std::vector<std::string> positional;
  bool help = false;
  for (const std::string& s : raw) {
    if (s == "--help") help = true;
  }
  for (const std::string& s : raw) {
    if (s.rfind("--", 0) == 0) break;
    positional.push_back(s);
  }
  const OpSpec* op = nullptr;
  if (positional.size() >= 2) op = FindOperation(positional[1]);
  else if (positional.size() == 1) op = FindOperation(positional[0]);
  if (help) {
    if (op) {
      *ctx.out << OperationHelp(*op);
    } else {
      *ctx.out << "usage: skeletonlab apply DOC OP [options]\n\noperations (`skeletonlab apply DOC OP "
                  "--help` lists an operation's options):\n"
               << OperationList();
    }
    return kExitOk;
  }
  if (positional.size() < 2)
    throw UsageError("apply: needs DOC and OP (see skeletonlab apply --help)");
  if (positional.size() > 2)
    throw UsageError("apply: unexpected argument '" + positional[2] + "' (options start with --)");
  if (!op)
    throw UsageError("apply: unknown operation '" + positional[1] +
                     "' (skeletonlab apply --help lists them)");
  std::vector<OptionSpec> specs = OptionSpecs(*op);
  for (const OptionSpec& s : BatchOptions()) specs.push_back(s);
  std::vector<std::string> rest(raw.begin() + 2, raw.end());
  ParsedArgs a = ParseArgs(rest, specs, "apply " + op->name);
  if (!a.positionals.empty())
    throw UsageError("apply " + op->name + ": unexpected argument '" + a.positionals[0] + "'");
  v1::ApplyCommandsRequest req;
  req.set_document(positional[0]);
  try {
    *req.add_commands() = BuildCommand(*op, a);
  } catch (const UsageError& e) {
    throw UsageError("apply " + op->name + ": " + e.what() + " (see apply DOC " + op->name +
                     " --help)");
  }
  SetBatchOptions(a, &req);
  return SendBatch(ctx, req, op->long_running, true);
}

int RunRecipe(Context& ctx, const ParsedArgs& a) {
  const std::string& path = a.positionals[1];
  std::string text;
  if (path == "-") {
    std::ostringstream s;
    s << std::cin.rdbuf();
    text = s.str();
  } else {
    RequireReadable(path);
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  nlohmann::json recipe;
  try {
    recipe = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError("run: " + path + " is not valid JSON: " + e.what());
  }
  if (recipe.is_object() && recipe.contains("operations")) recipe = recipe["operations"];
  if (!recipe.is_array())
    throw UsageError("run: " + path +
                     " must hold a JSON list of operations, such as "
                     "[{\"op\": \"remove-spurious\"}, {\"op\": \"resample\", \"all\": true, \"count\": 8}]");
  if (recipe.empty()) throw UsageError("run: " + path + " holds no operations");
  v1::ApplyCommandsRequest req;
  req.set_document(a.positionals[0]);
  bool long_running = false;
  for (std::size_t i = 0; i < recipe.size(); ++i) {
    const OpSpec* op = nullptr;
    *req.add_commands() =
        BuildCommandFromJson(recipe[i], "operation " + std::to_string(i + 1), &op);
    long_running = long_running || (op && op->long_running);
  }
  SetBatchOptions(a, &req);
  return SendBatch(ctx, req, long_running, false);
}

int UndoRedo(Context& ctx, const ParsedArgs& a, bool undo) {
  v1::UndoRequest req;
  req.set_document(a.positionals[0]);
  if (a.Has("expect-revision"))
    req.set_expected_revision(ParseUint(a.Get("expect-revision"), "--expect-revision"));
  auto r = undo ? ctx.client->Undo(req, ctx.Call()) : ctx.client->Redo(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j{{"revision", r->revision()}, {"step_revision", r->step_revision()}, {"op", r->op()}};
    AddDeltaJson(r->delta(), &j);
    PrintJson(ctx, j);
  } else {
    *ctx.out << "revision " << r->revision() << ": " << (undo ? "undid " : "redid ") << r->op()
             << " of revision " << r->step_revision() << "; " << DeltaSummary(r->delta()) << "\n";
  }
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> EditCommands() {
  std::vector<CommandSpec> c;
  c.push_back({"apply", "DOC OP [options]", "apply one operation (apply --help lists them)", "", {},
               0, 0, nullptr, RunApply});
  c.push_back({"undo", "DOC", "undo your latest step on a document", "",
               WithHelp({{"expect-revision", "R", "refuse unless the document is at revision R"}}),
               1, 1, [](Context& x, const ParsedArgs& a) { return UndoRedo(x, a, true); }, nullptr});
  c.push_back({"redo", "DOC", "redo your latest undone step", "",
               WithHelp({{"expect-revision", "R", "refuse unless the document is at revision R"}}),
               1, 1, [](Context& x, const ParsedArgs& a) { return UndoRedo(x, a, false); }, nullptr});
  c.push_back({"run", "DOC RECIPE.json", "apply a JSON list of operations as one batch",
               "RECIPE.json (or - for stdin) holds a list such as\n"
               "  [{\"op\": \"remove-spurious\", \"scale\": 1.2},\n"
               "   {\"op\": \"resample\", \"all\": true, \"count\": 8},\n"
               "   {\"op\": \"move\", \"nodes\": [3, 5], \"translation\": [0, 0, 1]}]\n"
               "whose keys are the options of `apply DOC OP --help`. All of it commits as one\n"
               "revision and one undo step, or nothing does.",
               WithHelp(BatchOptions()), 2, 2, RunRecipe, nullptr});
  return c;
}

}  // namespace skeletonlab::cli
