// Review commands: marking nodes reviewed, clearing marks, coverage and
// staleness, and the next unreviewed branch (docs/architecture.md,
// "Reviewing as a team").
#include <string>
#include <vector>

#include "commands/common.h"

namespace skeletonlab::cli {
namespace {

using client::Result;

// The target of `review mark` / `review clear`: exactly one of --branch,
// --nodes, --all.
v1::ReviewRequest ReviewTarget(const ParsedArgs& a, const char* command) {
  int targets = a.Has("branch") + a.Has("nodes") + a.Has("all");
  if (targets != 1)
    throw UsageError(std::string(command) + ": give one of --branch A-B, --nodes IDS, --all");
  v1::ReviewRequest req;
  req.set_document(a.positionals[0]);
  if (a.Has("branch")) {
    auto [x, y] = ParseLink(a.Get("branch"), "--branch");
    req.mutable_branch()->set_a(x);
    req.mutable_branch()->set_b(y);
  }
  for (const std::string& v : a.All("nodes"))
    for (std::uint64_t id : ParseIds(v, "--nodes")) req.add_nodes(id);
  req.set_all(a.Has("all"));
  return req;
}

std::string Percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * f);
  return buf;
}

// The status as --json: {"nodes", "coverage": {user: fraction}, "any",
// "stale": [{"user", "nodes", "changed_by", "revision"}], ...}.
Json StatusJson(const v1::ReviewStatus& s) {
  Json coverage = Json::object();
  Json users = Json::array();
  for (const v1::ReviewCoverage& c : s.users()) {
    coverage[c.user()] = c.coverage();
    users.push_back(Json{{"user", c.user()}, {"fresh", c.fresh()}, {"stale", c.stale()},
                         {"coverage", c.coverage()}});
  }
  Json stale = Json::array();
  for (const v1::StaleReviews& g : s.stale())
    stale.push_back(Json{{"user", g.user()},
                         {"nodes", std::vector<std::uint64_t>(g.nodes().begin(), g.nodes().end())},
                         {"changed_by", g.changed_by()},
                         {"revision", g.revision()}});
  return Json{{"document", s.document()}, {"revision", s.revision()}, {"nodes", s.nodes()},
              {"coverage", coverage},     {"any", s.any()},           {"any_nodes", s.any_fresh()},
              {"users", users},           {"stale", stale}};
}

void PrintStatusHuman(Context& ctx, const v1::ReviewStatus& s) {
  *ctx.out << Plural(s.nodes(), "node", "nodes") << " at revision " << s.revision()
           << "; reviewed by anyone: " << Plural(s.any_fresh(), "node", "nodes") << " ("
           << Percent(s.any()) << ")\n";
  if (s.users().empty()) {
    *ctx.out << "nobody has reviewed anything yet\n";
    return;
  }
  std::vector<std::vector<std::string>> rows;
  for (const v1::ReviewCoverage& c : s.users())
    rows.push_back({c.user(), std::to_string(c.fresh()), Percent(c.coverage()),
                    std::to_string(c.stale())});
  PrintTable(*ctx.out, {"USER", "REVIEWED", "COVERAGE", "STALE"}, rows);
  for (const v1::StaleReviews& g : s.stale())
    *ctx.out << g.user() << "'s review of " << (g.nodes_size() == 1 ? "node " : "nodes ")
             << IdList(std::vector<std::uint64_t>(g.nodes().begin(), g.nodes().end()), 20)
             << " is stale: changed by " << g.changed_by() << " at revision " << g.revision()
             << "\n";
}

int RunReviewChange(Context& ctx, const ParsedArgs& a, bool clear) {
  v1::ReviewRequest req = ReviewTarget(a, clear ? "review clear" : "review mark");
  Result<v1::ReviewStatus> r =
      clear ? ctx.client->ClearReview(req, ctx.Call()) : ctx.client->MarkReviewed(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  std::vector<std::uint64_t> changed(r->changed().begin(), r->changed().end());
  if (ctx.json) {
    Json j = StatusJson(*r);
    j[clear ? "cleared" : "marked"] = changed;
    PrintJson(ctx, j);
    return kExitOk;
  }
  if (changed.empty())
    *ctx.out << (clear ? "no mark of yours to clear there\n"
                       : "nothing new: your marks there are fresh already\n");
  else
    *ctx.out << (clear ? "cleared your marks on " : "marked ")
             << Plural(changed.size(), "node", "nodes") << " (" << IdList(changed, 20) << ")"
             << (clear ? "" : " reviewed at revision " + std::to_string(r->revision())) << "\n";
  PrintStatusHuman(ctx, *r);
  return kExitOk;
}

int RunReviewMark(Context& ctx, const ParsedArgs& a) { return RunReviewChange(ctx, a, false); }
int RunReviewClear(Context& ctx, const ParsedArgs& a) { return RunReviewChange(ctx, a, true); }

int RunReviewStatus(Context& ctx, const ParsedArgs& a) {
  v1::ReviewStatusRequest req;
  req.set_document(a.positionals[0]);
  if (auto rev = RevisionArg(a, "revision")) req.set_revision(*rev);
  auto r = ctx.client->GetReviewStatus(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json)
    PrintJson(ctx, StatusJson(*r));
  else
    PrintStatusHuman(ctx, *r);
  return kExitOk;
}

int RunReviewNext(Context& ctx, const ParsedArgs& a) {
  v1::NextUnreviewedRequest req;
  req.set_document(a.positionals[0]);
  req.set_team(a.Has("team"));
  auto r = ctx.client->NextUnreviewed(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  std::vector<std::uint64_t> nodes(r->nodes().begin(), r->nodes().end());
  const bool isolated = r->found() && !r->has_branch();
  std::string name = r->has_branch()
                         ? std::to_string(r->branch().a()) + "-" + std::to_string(r->branch().b())
                         : "";
  if (ctx.json) {
    Json j{{"document", req.document()}, {"team", req.team()}, {"remaining", r->remaining()}};
    j["branch"] = r->has_branch() ? Json(name) : Json(nullptr);
    j["nodes"] = nodes;
    PrintJson(ctx, j);
    return kExitOk;
  }
  if (!r->found()) {
    *ctx.out << (req.team() ? "every node has a fresh review mark\n"
                            : "you have reviewed every node (fresh marks)\n");
    return kExitOk;
  }
  *ctx.out << (isolated ? "isolated node " + std::to_string(nodes.front()) : "branch " + name)
           << ": " << Plural(nodes.size(), "node", "nodes") << " not reviewed"
           << (req.team() ? " by anyone" : " by you") << " (" << IdList(nodes, 20) << "); "
           << r->remaining() << " left in all\n";
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> ReviewCommands() {
  std::vector<OptionSpec> target = {
      {"branch", "A-B", "the nodes of the branch (any link of it, or its two ends)"},
      {"nodes", "IDS", "these nodes", true},
      {"all", "", "every node (review clear: every mark of yours)"}};
  std::vector<CommandSpec> c;
  c.push_back({"review mark", "DOC (--branch A-B | --nodes IDS | --all)",
               "mark nodes reviewed by you at the current revision",
               "A mark goes stale when a later revision changes the node (position, radius, "
               "links, type, tags) or removes it. Marking makes no revision.",
               WithHelp(target), 1, 1, RunReviewMark, nullptr});
  c.push_back({"review clear", "DOC (--branch A-B | --nodes IDS | --all)",
               "clear your review marks", "", WithHelp(target), 1, 1, RunReviewClear, nullptr});
  c.push_back({"review status", "DOC", "review coverage per user and for the team, stale marks",
               "Coverage is the fraction of the current nodes with a fresh mark. With --revision, "
               "the marks as they were while revision R was current, against its nodes.",
               WithHelp({{"revision", "R", "as they were while revision R was current"}}), 1, 1,
               RunReviewStatus, nullptr});
  c.push_back({"review next", "DOC [--team]",
               "the next branch with nodes you have not reviewed",
               "Branches in a stable order (by name). With --team: nodes nobody has reviewed.",
               WithHelp({{"team", "", "nodes without a fresh mark of anyone"}}), 1, 1,
               RunReviewNext, nullptr});
  return c;
}

}  // namespace skeletonlab::cli
