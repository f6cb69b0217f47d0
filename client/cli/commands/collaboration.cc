// Collaboration commands: selection (presence), comments, sharing.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "commands/common.h"
#include "operations.h"

namespace skeletonlab::cli {
namespace {

using client::Error;
using client::Result;

int RunSelect(Context& ctx, const ParsedArgs& a) {
  const std::string& doc = a.positionals[0];
  v1::SelectionHistoryRequest hist;
  hist.set_document(doc);
  Result<v1::Selection> r = Error::Make(grpc::StatusCode::INTERNAL, "no selection call");
  int targets = a.Has("nodes") + (a.Has("branches") || a.Has("branch")) + a.Has("kind") +
                a.Has("all") + a.Has("all-branches") + a.Has("none") + a.Has("type") +
                a.Has("tag");
  int history = a.Has("undo") + a.Has("redo");
  int modes = a.Has("add") + a.Has("remove") + a.Has("toggle");
  if (history > 1 || (history && (targets || modes)))
    throw UsageError("select: --undo and --redo go alone");
  if (targets > 1)
    throw UsageError("select: give one target: --nodes, --branch, --kind, --type, --tag, --all, "
                     "--all-branches or --none");
  if (modes > 1) throw UsageError("select: give one of --add, --remove, --toggle");
  if (a.Has("branch-nodes") && !(a.Has("branches") || a.Has("branch")))
    throw UsageError("select: --branch-nodes goes with --branch");
  if (modes && !targets) throw UsageError("select: --add/--remove/--toggle need a target");
  if (a.Has("undo")) {
    r = ctx.client->UndoSelection(hist, ctx.Call());
  } else if (a.Has("redo")) {
    r = ctx.client->RedoSelection(hist, ctx.Call());
  } else if (!targets) {
    r = ctx.client->GetSelection(hist, ctx.Call());
  } else {
    v1::SetSelectionRequest req;
    req.set_document(doc);
    req.set_mode(a.Has("add")      ? v1::SetSelectionRequest::ADD
                 : a.Has("remove") ? v1::SetSelectionRequest::REMOVE
                 : a.Has("toggle") ? v1::SetSelectionRequest::TOGGLE
                                   : v1::SetSelectionRequest::REPLACE);
    for (const std::string& v : a.All("nodes"))
      for (std::uint64_t id : ParseIds(v, "--nodes")) req.add_nodes(id);
    for (const char* name : {"branch", "branches"})
      for (const std::string& v : a.All(name))
        for (auto [x, y] : ParseLinks(v, std::string("--") + name)) {
          v1::Link* l = req.add_branches();
          l->set_a(x);
          l->set_b(y);
        }
    req.set_branch_nodes(a.Has("branch-nodes"));
    if (a.Has("kind")) {
      static const v1::NodeKind kKinds[] = {v1::NODE_KIND_LEAF, v1::NODE_KIND_JOINT,
                                            v1::NODE_KIND_BRANCHING, v1::NODE_KIND_ARTICULATION,
                                            v1::NODE_KIND_ISOLATED};
      req.set_kind(kKinds[ParseChoice(a.Get("kind"),
                                      {"leaf", "joint", "branching", "articulation", "isolated"},
                                      "--kind")]);
    }
    if (a.Has("type"))
      req.set_type(ParseNamedNumber(a.Get("type"), v1::NodeType_descriptor(), "--type"));
    if (a.Has("tag")) {
      if (a.Get("tag").empty()) throw UsageError("select: --tag needs a tag name");
      req.set_tag(a.Get("tag"));
    }
    req.set_all(a.Has("all"));
    req.set_all_branches(a.Has("all-branches"));
    req.set_none(a.Has("none"));
    r = ctx.client->SetSelection(req, ctx.Call());
  }
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    PrintJson(ctx, SelectionJson(*r));
  } else {
    std::vector<std::uint64_t> nodes(r->nodes().begin(), r->nodes().end());
    *ctx.out << r->user() << " selects " << nodes.size() << (nodes.size() == 1 ? " node" : " nodes");
    if (!nodes.empty()) *ctx.out << " (" << IdList(nodes, 30) << ")";
    *ctx.out << " and " << r->branches_size() << (r->branches_size() == 1 ? " branch" : " branches");
    if (r->branches_size()) {
      *ctx.out << " (";
      int n = 0;
      for (const v1::Link& l : r->branches()) *ctx.out << (n++ ? ", " : "") << l.a() << "-" << l.b();
      *ctx.out << ")";
    }
    *ctx.out << "\n";
  }
  return kExitOk;
}

std::string Anchor(const v1::Comment& c) {
  if (c.has_node()) return "node " + std::to_string(c.node());
  if (c.has_branch() && (c.branch().a() || c.branch().b()))
    return "branch " + std::to_string(c.branch().a()) + "-" + std::to_string(c.branch().b());
  return "document";
}

int RunComment(Context& ctx, const ParsedArgs& a) {
  const std::string& doc = a.positionals[0];
  int actions =
      a.Has("edit") + a.Has("resolve") + a.Has("reopen") + a.Has("delete") + a.Has("reply");
  if (actions > 1)
    throw UsageError("comment: give one of --reply, --edit, --resolve, --reopen, --delete");
  if (a.Has("node") && a.Has("branch")) throw UsageError("comment: give --node or --branch, not both");
  if (actions && (a.Has("node") || a.Has("branch")))
    throw UsageError("comment: --node and --branch anchor a new comment only (a reply takes "
                     "its thread's anchor)");
  Result<v1::Comment> r = Error::Make(grpc::StatusCode::INTERNAL, "no comment call");
  if (a.Has("delete")) {
    v1::DeleteCommentRequest req;
    req.set_document(doc);
    req.set_comment(a.Get("delete"));
    auto d = ctx.client->DeleteComment(req, ctx.Call());
    if (!d.ok()) return Refused(ctx, d.error());
    if (ctx.json)
      PrintJson(ctx, Json{{"deleted", req.comment()}});
    else
      *ctx.out << "deleted comment " << req.comment() << "\n";
    return kExitOk;
  }
  if (a.Has("resolve") || a.Has("reopen")) {
    if (a.Has("text")) throw UsageError("comment: --text goes with a new comment or --edit");
    v1::ResolveCommentRequest req;
    req.set_document(doc);
    req.set_comment(a.Has("resolve") ? a.Get("resolve") : a.Get("reopen"));
    req.set_resolved(a.Has("resolve"));
    r = ctx.client->ResolveComment(req, ctx.Call());
  } else {
    if (!a.Has("text")) throw UsageError("comment: needs --text TEXT");
    if (a.Has("edit")) {
      v1::EditCommentRequest req;
      req.set_document(doc);
      req.set_comment(a.Get("edit"));
      req.set_text(a.Get("text"));
      r = ctx.client->EditComment(req, ctx.Call());
    } else {
      v1::AddCommentRequest req;
      req.set_document(doc);
      req.set_text(a.Get("text"));
      if (a.Has("reply")) req.set_reply_to(a.Get("reply"));
      if (a.Has("node")) req.set_node(ParseId(a.Get("node"), "--node"));
      if (a.Has("branch")) {
        auto [x, y] = ParseLink(a.Get("branch"), "--branch");
        req.mutable_branch()->set_a(x);
        req.mutable_branch()->set_b(y);
      }
      r = ctx.client->AddComment(req, ctx.Call());
    }
  }
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json)
    PrintJson(ctx, CommentJson(*r));
  else
    *ctx.out << "comment " << r->id()
             << (r->reply_to().empty() ? "" : " (a reply to " + r->reply_to() + ")") << " on "
             << Anchor(*r) << " by " << r->author()
             << (r->resolved() ? " (resolved)" : "") << ": " << r->text() << "\n";
  return kExitOk;
}

int RunComments(Context& ctx, const ParsedArgs& a) {
  v1::ListCommentsRequest req;
  req.set_document(a.positionals[0]);
  req.set_include_resolved(a.Has("all"));
  if (auto rev = RevisionArg(a, "revision")) req.set_revision(*rev);
  auto r = ctx.client->ListComments(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  // Threads: each first comment with its replies, oldest first; a reply is
  // listed with its thread (and only when the thread is).
  std::vector<const v1::Comment*> roots;
  std::map<std::string, std::vector<const v1::Comment*>> replies;
  for (const v1::Comment& c : r->comments()) {
    if (c.reply_to().empty())
      roots.push_back(&c);
    else
      replies[c.reply_to()].push_back(&c);
  }
  if (ctx.json) {
    Json list = Json::array();
    for (const v1::Comment* c : roots) {
      Json j = CommentJson(*c);
      Json rs = Json::array();
      for (const v1::Comment* x : replies[c->id()]) rs.push_back(CommentJson(*x));
      j["replies"] = std::move(rs);
      list.push_back(std::move(j));
    }
    PrintJson(ctx, Json{{"document", req.document()}, {"comments", list}});
    return kExitOk;
  }
  if (r->comments().empty()) {
    *ctx.out << (a.Has("all") ? "no comments\n" : "no open comments (--all shows resolved ones)\n");
    return kExitOk;
  }
  std::vector<std::vector<std::string>> rows;
  auto state = [](const v1::Comment& c) {
    std::string s = c.resolved() ? "resolved" : "open";
    if (c.resolved() && !c.resolved_by().empty()) s += " by " + c.resolved_by();
    if (c.orphaned()) s += ", orphaned";
    return s;
  };
  for (const v1::Comment* c : roots) {
    rows.push_back({c->id(), c->author(),
                    Anchor(*c) + (c->orphaned() ? " (gone)" : ""), state(*c),
                    FormatTime(c->update_time_ms()), c->text()});
    for (const v1::Comment* x : replies[c->id()])
      rows.push_back({"  " + x->id(), x->author(), "reply to " + c->id(), "",
                      FormatTime(x->update_time_ms()), x->text()});
  }
  PrintTable(*ctx.out, {"ID", "AUTHOR", "ANCHOR", "STATE", "UPDATED", "TEXT"}, rows);
  return kExitOk;
}

int RunShare(Context& ctx, const ParsedArgs& a) {
  static const std::vector<std::string> kRoles = {"editor", "viewer", "none"};
  std::size_t role = ParseChoice(a.positionals[2], kRoles, "ROLE");
  v1::ShareDocumentRequest req;
  req.set_id(a.positionals[0]);
  req.set_user(a.positionals[1]);
  req.set_role(role == 2 ? "" : kRoles[role]);  // none revokes
  auto r = ctx.client->ShareDocument(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json shares = Json::array();
    for (const v1::DocumentShare& sh : r->shares())
      shares.push_back(Json{{"user", sh.user()}, {"role", sh.role()}});
    PrintJson(ctx, Json{{"document", req.id()},
                        {"user", req.user()},
                        {"role", req.role().empty() ? Json(nullptr) : Json(req.role())},
                        {"shares", shares}});
    return kExitOk;
  }
  if (req.role().empty())
    *ctx.out << "revoked " << req.user() << "'s access to " << req.id() << "\n";
  else
    *ctx.out << "shared " << req.id() << " with " << req.user() << " as " << req.role() << "\n";
  std::vector<std::vector<std::string>> rows;
  for (const v1::DocumentShare& sh : r->shares()) rows.push_back({sh.user(), sh.role()});
  if (!rows.empty()) PrintTable(*ctx.out, {"USER", "ROLE"}, rows);
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> CollaborationCommands() {
  std::vector<CommandSpec> c;
  c.push_back({"select", "DOC [target] [--add|--remove|--toggle]",
               "set, change or show your selection (no target: show it)", "",
               WithHelp({{"nodes", "IDS", "these nodes", true},
                          {"branch", "A-B[,C-D...]", "these branches", true},
                          {"branches", "A-B[,C-D...]", "the same as --branch", true},
                          {"branch-nodes", "", "with --branch: select the branches' nodes"},
                          {"kind", "K", "every leaf, joint, branching, articulation or isolated node"},
                          {"type", "TYPE",
                           "every node of this SWC type, a number or a name; names: " +
                               NamedNumberList(v1::NodeType_descriptor())},
                          {"tag", "NAME", "every node that carries this tag"},
                          {"all", "", "every node"},
                          {"all-branches", "", "every branch"},
                          {"none", "", "clear the selection"},
                          {"add", "", "add to the selection"},
                          {"remove", "", "remove from the selection"},
                          {"toggle", "", "toggle in the selection"},
                          {"undo", "", "undo your last selection change"},
                          {"redo", "", "redo it"}}),
               1, 1, RunSelect, nullptr});
  c.push_back({"comment", "DOC [--node ID | --branch A-B | --reply COMMENT] --text TEXT",
               "add a review comment or a reply (or edit, resolve, reopen, delete one)", "",
               WithHelp({{"node", "ID", "anchor the comment to a node"},
                          {"reply", "COMMENT", "reply to COMMENT (joins its thread)"},
                          {"branch", "A-B", "anchor it to a branch"},
                          {"text", "TEXT", "the comment"},
                          {"edit", "COMMENT", "change the text of comment COMMENT"},
                          {"resolve", "COMMENT", "mark it resolved"},
                          {"reopen", "COMMENT", "mark it open again"},
                          {"delete", "COMMENT", "delete it"}}),
               1, 1, RunComment, nullptr});
  c.push_back({"comments", "DOC", "the document's open comments", "",
               WithHelp({{"all", "", "include resolved comments"},
                         {"revision", "R", "as they were while revision R was current"}}),
               1, 1, RunComments, nullptr});
  c.push_back({"share", "DOC USER ROLE", "share a document as editor or viewer (owner only)",
               "ROLE is editor (may edit), viewer (may read, watch, select and comment) or none\n"
               "(revokes USER's access). Roles restrict only on a server with authentication.",
               WithHelp({}), 3, 3, RunShare, nullptr});
  return c;
}

}  // namespace skeletonlab::cli
