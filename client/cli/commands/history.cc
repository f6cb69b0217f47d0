// History commands: the log, restore, and the live change feed.
#include <algorithm>
#include <map>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "commands/common.h"
#include "operations.h"

namespace skeletonlab::cli {
namespace {

using client::Error;
using client::Result;

int RunLog(Context& ctx, const ParsedArgs& a) {
  std::uint64_t limit = a.Has("limit") ? ParseUint(a.Get("limit"), "--limit") : 20;
  v1::ListRevisionsRequest req;
  req.set_document(a.positionals[0]);
  req.set_include_annotations(!a.Has("edits-only"));
  std::vector<v1::Revision> revisions;
  for (;;) {
    std::uint64_t want = limit == 0 ? 1000 : std::min<std::uint64_t>(1000, limit - revisions.size());
    req.set_page_size(static_cast<std::uint32_t>(want));
    auto r = ctx.client->ListRevisions(req, ctx.Call());
    if (!r.ok()) return Refused(ctx, r.error());
    for (const v1::Revision& rev : r->revisions()) revisions.push_back(rev);
    if (limit != 0 && revisions.size() >= limit) {
      revisions.resize(limit);
      break;
    }
    if (r->next_page_token().empty()) break;
    req.set_page_token(r->next_page_token());
  }
  if (ctx.json) {
    Json list = Json::array();
    for (const v1::Revision& r : revisions) list.push_back(RevisionJson(r));
    PrintJson(ctx, Json{{"document", req.document()}, {"revisions", list}});
    return kExitOk;
  }
  // An undo, redo or restore names the revision it acted on, and that
  // revision's operation when the listing holds it.
  std::map<std::uint64_t, std::string> ops;
  for (const v1::Revision& r : revisions) ops[r.revision()] = r.op();
  std::vector<std::vector<std::string>> rows;
  for (const v1::Revision& r : revisions) {
    std::string op = r.op();
    if (r.has_of_revision()) {
      op = r.kind() + " of revision " + std::to_string(r.of_revision());
      auto it = ops.find(r.of_revision());
      if (it != ops.end()) op += " (" + it->second + ")";
    }
    rows.push_back({std::to_string(r.revision()), FormatTime(r.time_ms()), r.author(), r.kind(),
                    op, r.summary()});
  }
  PrintTable(*ctx.out, {"REVISION", "TIME", "AUTHOR", "KIND", "OP", "SUMMARY"}, rows);
  return kExitOk;
}

int RunRestore(Context& ctx, const ParsedArgs& a) {
  v1::RestoreRevisionRequest req;
  req.set_document(a.positionals[0]);
  req.set_revision(ParseUint(a.positionals[1], "REVISION"));
  auto r = ctx.client->RestoreRevision(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j{{"revision", r->revision()}, {"restored", req.revision()}};
    AddDeltaJson(r->delta(), &j);
    PrintJson(ctx, j);
  } else if (DeltaEmpty(r->delta())) {
    *ctx.out << "nothing changed: revision " << r->revision() << " already holds revision "
             << req.revision() << "'s skeleton\n";
  } else {
    *ctx.out << "revision " << r->revision() << ": restored revision " << req.revision() << "; "
             << DeltaSummary(r->delta()) << "\n";
    // Restore is of the skeleton: review state is not history.
    *ctx.out << "comments and review marks stay as they are (marks on nodes this changed are "
                "now stale)\n";
  }
  return kExitOk;
}

int RunWatch(Context& ctx, const ParsedArgs& a) {
  v1::WatchRequest req;
  req.set_id(a.positionals[0]);
  req.set_from_revision(RevisionArg(a, "from").value_or(0));
  bool skeleton = a.Has("skeleton");
  req.set_include_skeleton(skeleton);
  std::uint64_t count = a.Has("count") ? ParseUint(a.Get("count"), "--count") : 0;
  bool heartbeats = a.Has("heartbeats");
  std::vector<std::string> only;
  if (a.Has("only")) {
    static const std::vector<std::string> kKinds = {"snapshot", "change",    "presence",
                                                    "comment",  "heartbeat", "review"};
    std::string list = a.Get("only");
    std::size_t i = 0;
    while (i <= list.size()) {
      std::size_t j = std::min(list.find(',', i), list.size());
      only.push_back(kKinds[ParseChoice(list.substr(i, j - i), kKinds, "--only")]);
      i = j + 1;
    }
    if (std::find(only.begin(), only.end(), "heartbeat") != only.end()) heartbeats = true;
  }
  std::unique_ptr<client::WatchStream> stream = ctx.client->Watch(req, ctx.Call());
  v1::WatchEvent e;
  std::uint64_t printed = 0;
  bool done = false;
  while (!done && stream->Read(&e)) {
    if (e.has_heartbeat() && !heartbeats) continue;
    if (!only.empty()) {
      std::string kind = e.has_snapshot()   ? "snapshot"
                         : e.has_change()   ? "change"
                         : e.has_presence() ? "presence"
                         : e.has_comment()  ? "comment"
                         : e.has_review()   ? "review"
                                            : "heartbeat";
      if (std::find(only.begin(), only.end(), kind) == only.end()) continue;
    }
    if (ctx.json)
      *ctx.out << WatchEventJson(e).dump() << std::endl;
    else
      *ctx.out << WatchEventLine(e) << std::endl;
    if (count && ++printed >= count) done = true;
  }
  if (done) {
    stream->Cancel();
    while (stream->Read(&e)) {
    }
    stream->Finish().ok();
    return kExitOk;
  }
  Result<void> end = stream->Finish();
  if (ctx.cancel->cancelled()) return kExitOk;  // Ctrl-C is how a watch normally ends
  if (!end.ok()) return Refused(ctx, end.error());
  *ctx.err << "the server ended the change feed\n";
  return kExitRefused;
}

}  // namespace

std::vector<CommandSpec> HistoryCommands() {
  std::vector<CommandSpec> c;
  c.push_back({"log", "DOC", "the document's revisions, newest first, with its comments and reviews",
               "Comments and review marks make no revision: each is listed after the revision "
               "that was current when it was made (kinds comment and review).",
               WithHelp({{"limit", "N", "at most N entries (default 20; 0 for all)"},
                         {"edits-only", "", "only the revisions, without comments and reviews"}}),
               1, 1, RunLog, nullptr});
  c.push_back({"restore", "DOC REVISION", "make an old revision current (as a new revision)", "",
               WithHelp({}), 2, 2, RunRestore, nullptr});
  c.push_back({"watch", "DOC", "print the document's events as they happen (Ctrl-C stops)",
               "The first event is a snapshot (or, with --from, the changes after R while the "
               "server still has them). With --json, one JSON object per line.",
               WithHelp({{"from", "R", "resume after revision R"},
                          {"count", "N", "stop after N events"},
                          {"heartbeats", "", "print heartbeats too"},
                          {"only", "KINDS",
                           "only these events: snapshot, change, presence, comment, review, heartbeat "
                           "(comma-separated)"},
                          {"skeleton", "", "include the nodes and links in snapshots"}}),
               1, 1, RunWatch, nullptr});
  return c;
}

}  // namespace skeletonlab::cli
