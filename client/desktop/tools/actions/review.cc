// The Review menu (docs/architecture.md, "Reviewing as a team"): review
// mode, the review marks shown outside it, marking and clearing the caller's
// marks, and the next unreviewed branch (the caller's, or the team's). Marks
// are annotations on the server (MarkReviewed, ClearReview: no revision, a
// viewer may review); what is drawn is the server's answer
// (ReviewTracker, model/review_marks.h).
#include <set>

#include "client/desktop/model/review_marks.h"
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

bool InReviewMode(const ActionContext& c) { return c.viewport()->review_mode(); }

// What a mark or a clear applies to: the selection (its nodes and every node
// of its branches; one selected branch as the branch itself), else the
// branch under the cursor (or the lone or branching node there). nullopt,
// with the reason shown, for nothing.
std::optional<v1::ReviewRequest> Target(ActionContext& c, const QString& what) {
  v1::ReviewRequest req;
  std::vector<std::uint64_t> nodes = c.SelectedNodes();
  std::vector<LinkPair> branches = c.SelectedBranches();
  if (nodes.empty() && branches.size() == 1) {
    *req.mutable_branch() = ToLink(branches.front());
    return req;
  }
  if (!nodes.empty() || !branches.empty()) {
    std::set<std::uint64_t> all(nodes.begin(), nodes.end());
    for (const LinkPair& b : branches)
      if (auto path = c.mirror().Branch(b)) all.insert(path->nodes.begin(), path->nodes.end());
    for (std::uint64_t n : all) req.add_nodes(n);
    return req;
  }
  if (auto at = c.viewport()->mouse_position())
    if (auto t = c.viewport()->ReviewTargetAt(*at)) {
      if (t->branch)
        *req.mutable_branch() = ToLink(*t->branch);
      else
        for (std::uint64_t n : t->nodes) req.add_nodes(n);
      return req;
    }
  c.Error(QStringLiteral("%1 needs something to review: select nodes or branches, or point at a "
                         "branch in the view.")
              .arg(what));
  return std::nullopt;
}

void Mark(ActionContext& c) {
  const QString label = QStringLiteral("Mark reviewed");
  if (auto req = Target(c, label)) c.commander()->MarkReviewed(std::move(*req), label);
}

void Clear(ActionContext& c) {
  const QString label = QStringLiteral("Clear review");
  if (auto req = Target(c, label)) c.commander()->ClearReview(std::move(*req), label);
}

// Selects the first branch with nodes not reviewed (by the caller, or with
// `team` by anyone) and frames them.
void Next(ActionContext& c, bool team) {
  c.commander()->NextUnreviewed(team, [&c, team](const v1::NextUnreviewedResponse& r) {
    if (!r.found()) {
      c.Info(team ? QStringLiteral("Every node has a fresh review mark: the team has reviewed "
                                   "everything")
                  : QStringLiteral("Every node has a fresh review mark of yours"));
      return;
    }
    std::vector<std::uint64_t> nodes(r.nodes().begin(), r.nodes().end());
    c.commander()->SelectNodes(nodes, v1::SetSelectionRequest::REPLACE);
    c.viewport()->FrameNodes(nodes);
    const QString where =
        r.has_branch() ? QStringLiteral("branch %1-%2").arg(r.branch().a()).arg(r.branch().b())
                       : QStringLiteral("node %1").arg(nodes.front());
    c.Info(QStringLiteral("%1: %2 not reviewed by %3; %4 left in all")
               .arg(where, Counted(nodes.size(), "node", "nodes"),
                    team ? QStringLiteral("anyone") : QStringLiteral("you"))
               .arg(r.remaining()));
  });
}

const ActionRegistration kReviewMode{{
    .id = "review.mode",
    .label = "Review mode",
    .menu = "Review",
    .shortcut = "Ctrl+R",
    .tip = "Review the skeleton with the team: marks drawn in each reviewer's colour, stale ones "
           "dashed, the coverage in the status bar; Space marks, Backspace clears",
    .order = 10,
    .toolbar = true,
    .checkable = true,
    .run = [](ActionContext& c) { c.viewport()->SetReviewMode(!c.viewport()->review_mode()); },
    .checked = InReviewMode,
}};
const ActionRegistration kShowMarks{{
    .id = "review.show",
    .label = "Show review marks",
    .menu = "Review",
    .shortcut = "Alt+M",
    .tip = "Draw the review marks outside review mode too",
    .order = 20,
    .checkable = true,
    .run = [](ActionContext& c) { c.viewport()->SetShowReview(!c.viewport()->show_review()); },
    .checked = [](const ActionContext& c) { return c.viewport()->show_review(); },
}};
const ActionRegistration kMark{{
    .id = "review.mark",
    .label = "Mark reviewed",
    .menu = "Review",
    .shortcut = "Space",
    .tip = "Mark the selection, or the branch under the cursor, reviewed by you at this revision "
           "(in review mode)",
    .order = 30,
    .run = Mark,
    .enabled = InReviewMode,
}};
const ActionRegistration kClear{{
    .id = "review.clear",
    .label = "Clear my review marks",
    .menu = "Review",
    .shortcut = "Backspace",
    .tip = "Clear your review marks on the selection, or on the branch under the cursor (in "
           "review mode)",
    .order = 40,
    .run = Clear,
    .enabled = InReviewMode,
}};
const ActionRegistration kNext{{
    .id = "review.next",
    .label = "Next unreviewed branch",
    .menu = "Review",
    .shortcut = "Shift+N",
    .tip = "Select and frame the first branch with nodes you have not reviewed",
    .order = 50,
    .toolbar = true,
    .run = [](ActionContext& c) { Next(c, false); },
}};
const ActionRegistration kNextTeam{{
    .id = "review.next_team",
    .label = "Next branch nobody reviewed",
    .menu = "Review",
    .shortcut = "Alt+N",
    .tip = "Select and frame the first branch with nodes nobody has reviewed yet",
    .order = 60,
    .run = [](ActionContext& c) { Next(c, true); },
}};

}  // namespace
}  // namespace skeletonlab::desktop
