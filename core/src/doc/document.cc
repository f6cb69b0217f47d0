#include "skeletonlab/doc/document.h"

#include <algorithm>
#include <utility>

namespace skeletonlab {

namespace {

constexpr std::size_t kMessageConflicts = 10;  // conflicts spelled out in a message

Status RequireUser(std::string_view user) {
  if (user.empty())
    return Status::InvalidArgument("a user name is required").WithReason("EMPTY_USER");
  return Status::Ok();
}

std::string Subject(const Difference& d) {
  if (d.link) return "link " + ToString(*d.link);
  return "node " + ToString(d.node);
}

std::string ConflictMessage(const Difference& d, const std::optional<LastChange>& last) {
  std::string m = Subject(d);
  std::string who = last ? " by " + last->user + " at revision " + std::to_string(last->revision)
                         : std::string(" (no record of who changed it)");
  if (d.kind == DifferenceKind::kOther) {
    m += " differs";
    if (last)
      m += " (last changed" + who + ")";
    else
      m += who;
    if (!d.detail.empty()) m += ": " + d.detail;
    return m;
  }
  m += " ";
  m += DifferenceKindPhrase(d.kind);
  m += who;
  return m;
}

}  // namespace

std::size_t EditBytes(const Edit& e) {
  return sizeof(Edit) + sizeof(Node) * (e.added_nodes.size() + e.removed_nodes.size()) +
         sizeof(NodeChange) * e.changed_nodes.size() +
         sizeof(Link) * (e.added_links.size() + e.removed_links.size());
}

Document::Document(Skeleton skeleton, std::uint64_t revision, DocumentOptions options)
    : skeleton_(std::move(skeleton)), revision_(revision), options_(options) {
  if (options_.max_undo_steps == 0) options_.max_undo_steps = 1;
}

Status Document::CheckRevision(std::uint64_t expected) const {
  if (expected == revision_) return Status::Ok();
  return Status::Aborted("the document is at revision " + std::to_string(revision_) + ", not " +
                         std::to_string(expected))
      .WithReason("STALE_REVISION");
}

std::uint32_t Document::InternUser(std::string_view user) {
  auto it = user_ids_.find(user);
  if (it != user_ids_.end()) return it->second;
  auto id = static_cast<std::uint32_t>(user_names_.size());
  user_names_.emplace_back(user);
  user_ids_.emplace(std::string(user), id);
  return id;
}

bool Document::CanMerge(const UserHistory& history, const Edit& edit,
                        std::string_view merge_key) const {
  if (merge_key.empty() || history.undo.empty()) return false;
  const HistoryStep& top = history.undo.back();
  if (top.evicted) return false;
  if (top.merge_key != merge_key || top.revision != history.last_revision) return false;
  // Composing is only faithful when nobody else changed, since the top step, a
  // node the new edit touches (their change would be folded into the step),
  // and the step stays one consistent state only when nobody changed the nodes
  // it touched either. O(size of the step + size of the edit), as Compose.
  auto untouched_since = [&](NodeId id) {
    auto it = node_changes_.find(id);
    return it == node_changes_.end() || it->second.revision <= top.revision;
  };
  auto all_untouched = [&](const Edit& e) {
    for (const Node& n : e.added_nodes)
      if (!untouched_since(n.id)) return false;
    for (const Node& n : e.removed_nodes)
      if (!untouched_since(n.id)) return false;
    for (const NodeChange& c : e.changed_nodes)
      if (!untouched_since(c.after.id)) return false;
    for (const std::vector<Link>* links : {&e.added_links, &e.removed_links})
      for (const Link& l : *links)
        if (!untouched_since(l.a) || !untouched_since(l.b)) return false;
    return true;
  };
  return all_untouched(edit) && all_untouched(top.edit);
}

void Document::RecordApplied(std::string_view user, const Edit& applied) {
  ++revision_;
  if (applied.empty()) return;
  Record r{revision_, InternUser(user)};
  for (const Node& n : applied.added_nodes) node_changes_[n.id] = r;
  for (const Node& n : applied.removed_nodes) node_changes_[n.id] = r;
  for (const NodeChange& c : applied.changed_nodes) node_changes_[c.after.id] = r;
  for (const std::vector<Link>* links : {&applied.added_links, &applied.removed_links}) {
    for (const Link& l : *links) {
      link_changes_[l] = r;
      node_changes_[l.a] = r;
      node_changes_[l.b] = r;
    }
  }
  if (applied.removed_nodes.empty() && applied.removed_links.empty()) return;
  for (auto& [name, selection] : selections_) selection.Prune(applied);
}

void Document::Trim(std::deque<HistoryStep>* stack) const {
  while (stack->size() > options_.max_undo_steps) stack->pop_front();
}

StatusOr<PreparedCommit> Document::PrepareCommit(std::string_view user, Edit edit_in,
                                                 std::string_view op,
                                                 std::string_view merge_key) const {
  SKL_RETURN_IF_ERROR(RequireUser(user));
  SKL_RETURN_IF_ERROR(CheckApplicable(skeleton_, edit_in));
  PreparedCommit p;
  p.kind = PreparedCommit::Kind::kEdit;
  p.user = std::string(user);
  p.base_revision = revision_;
  p.revision = revision_ + 1;
  p.edit = std::move(edit_in);
  p.op = std::string(op);
  p.merge_key = std::string(merge_key);
  const Edit& edit = p.edit;
  if (edit.empty()) return p;  // a revision, but no undo step
  const UserHistory* h = History(user);
  if (h != nullptr && !h->redo.empty()) p.redo.kind = StackEffect::Kind::kClear;
  p.merge = h != nullptr && CanMerge(*h, edit, merge_key);
  if (p.merge) {
    HistoryStep top = h->undo.back();
    top.edit = Compose(top.edit, edit);
    top.revision = p.revision;
    if (top.edit.empty()) {
      p.undo.kind = StackEffect::Kind::kPop;  // the drag came back to its start
    } else {
      p.undo.kind = StackEffect::Kind::kReplaceTop;
      p.undo.step = std::move(top);
    }
    return p;
  }
  p.undo.kind = StackEffect::Kind::kPush;
  p.undo.step.revision = p.revision;
  p.undo.step.op = p.op;
  p.undo.step.merge_key = p.merge_key;
  p.undo.drops_oldest = h != nullptr && h->undo.size() >= options_.max_undo_steps;
  return p;
}

void Document::ApplyStackEffect(std::deque<HistoryStep>* stack, StackEffect effect, Edit* edit) {
  switch (effect.kind) {
    case StackEffect::Kind::kNone: return;
    case StackEffect::Kind::kClear: stack->clear(); return;
    case StackEffect::Kind::kPop:
      SKL_CHECK(!stack->empty());
      stack->pop_back();
      return;
    case StackEffect::Kind::kReplaceTop:
      SKL_CHECK(!stack->empty());
      history_bytes_bound_ += EditBytes(effect.step.edit);
      stack->back() = std::move(effect.step);
      return;
    case StackEffect::Kind::kPush:
      effect.step.edit = std::move(*edit);
      history_bytes_bound_ += EditBytes(effect.step.edit);
      stack->push_back(std::move(effect.step));
      Trim(stack);
      return;
  }
}

std::uint64_t Document::Execute(PreparedCommit p) {
  // Prepared against this very state: nothing can fail any more.
  SKL_CHECK(p.base_revision == revision_);
  SKL_CHECK(Apply(p.edit, &skeleton_).ok());
  RecordApplied(p.user, p.edit);
  const bool touches_history =
      p.kind != PreparedCommit::Kind::kEdit || !p.edit.empty();
  if (!touches_history) return revision_;
  auto it = histories_.find(p.user);
  if (it == histories_.end()) it = histories_.emplace(p.user, UserHistory()).first;
  UserHistory& h = it->second;
  h.last_revision = revision_;
  // The undo stack's effect first: for an undo the step pops before the
  // inverse is pushed on redo, and only one of the two pushes takes the edit.
  ApplyStackEffect(&h.undo, std::move(p.undo), &p.edit);
  ApplyStackEffect(&h.redo, std::move(p.redo), &p.edit);
  EnforceHistoryBudget();
  return revision_;
}

StatusOr<std::uint64_t> Document::Commit(std::string_view user, const Edit& edit,
                                         std::string_view op, std::string_view merge_key) {
  SKL_ASSIGN_OR_RETURN(PreparedCommit p, PrepareCommit(user, edit, op, merge_key));
  return Execute(std::move(p));
}

StatusOr<BatchCommit> Document::CommitBatch(std::string_view user,
                                            std::span<const BatchCommand> commands,
                                            std::string_view op, std::string_view merge_key,
                                            bool validate_only) {
  SKL_RETURN_IF_ERROR(RequireUser(user));
  BatchCommit out;
  out.revision = revision_;
  if (commands.size() == 1) {
    // Nothing to apply tentatively: compute, then check or commit.
    StatusOr<OpResult> r = RunCommand(commands[0], skeleton_);
    if (!r.ok()) return r.status();
    out.reports.push_back(std::move(r->report));
    if (validate_only) {
      Status st = CheckApplicable(skeleton_, r->edit);
      if (!st.ok()) return st;
      out.edit = std::move(r->edit);
      return out;
    }
    StatusOr<std::uint64_t> committed = Commit(user, r->edit, op, merge_key);
    if (!committed.ok()) return committed.status();
    out.revision = *committed;
    out.committed = true;
    out.edit = std::move(r->edit);
    return out;
  }
  SKL_ASSIGN_OR_RETURN(BatchResult b, RunBatch(&skeleton_, commands));
  out.reports = std::move(b.reports);
  // Back to where the batch started; then the composition commits as one
  // edit through the one commit path.
  SKL_CHECK(Apply(Inverse(b.edit), &skeleton_).ok());
  if (validate_only) {
    out.edit = std::move(b.edit);
    return out;
  }
  SKL_ASSIGN_OR_RETURN(out.revision, Commit(user, b.edit, op, merge_key));
  out.committed = true;
  out.edit = std::move(b.edit);
  return out;
}

std::vector<Conflict> Document::ConflictsFor(const Edit& step) const {
  std::vector<Difference> diffs = FindDifferences(skeleton_, step);
  std::vector<Conflict> out;
  if (diffs.empty()) {
    // Only a malformed stored step gets here; CheckApplicable names it.
    Status st = CheckApplicable(skeleton_, Inverse(step));
    if (st.ok()) return out;
    if (st.nodes().empty()) {
      Conflict c;
      c.difference.kind = DifferenceKind::kOther;
      c.difference.detail = st.message();
      c.message = "the step cannot be reverted: " + st.message();
      out.push_back(std::move(c));
      return out;
    }
    for (NodeId id : st.nodes()) {
      Difference d;
      d.kind = DifferenceKind::kOther;
      d.node = id;
      d.detail = st.message();
      diffs.push_back(std::move(d));
    }
  }
  out.reserve(diffs.size());
  for (Difference& d : diffs) {
    Conflict c;
    c.nodes = d.Nodes();
    if (d.link) {
      c.last_change = LastChangeOf(*d.link);
    } else {
      c.last_change = LastChangeOf(d.node);
    }
    c.message = ConflictMessage(d, c.last_change);
    c.difference = std::move(d);
    out.push_back(std::move(c));
  }
  return out;
}

StatusOr<PreparedCommit> Document::PrepareRevert(std::string_view user, bool undo) const {
  SKL_RETURN_IF_ERROR(RequireUser(user));
  const char* verb = undo ? "undo" : "redo";
  const UserHistory* h = History(user);
  const std::deque<HistoryStep>* from = nullptr;
  const std::deque<HistoryStep>* to = nullptr;
  if (h != nullptr) {
    from = undo ? &h->undo : &h->redo;
    to = undo ? &h->redo : &h->undo;
  }
  if (from == nullptr || from->empty())
    return Status::FailedPrecondition(std::string(user) + " has nothing to " + verb + " here")
        .WithReason(undo ? "NOTHING_TO_UNDO" : "NOTHING_TO_REDO");
  const HistoryStep& step = from->back();
  if (step.evicted)
    return Status::FailedPrecondition("the step to " + std::string(verb) + " (revision " +
                                      std::to_string(step.revision) +
                                      ") is not in memory; reload it first")
        .WithReason("STEP_NOT_LOADED");
  std::vector<Conflict> conflicts = ConflictsFor(step.edit);
  Edit inverse;
  Status applicable = Status::Ok();
  if (conflicts.empty()) {
    inverse = Inverse(step.edit);
    applicable = CheckApplicable(skeleton_, inverse);
  }
  if (!conflicts.empty() || !applicable.ok()) {
    std::string message = std::string("cannot ") + verb + " " + step.op + " (revision " +
                          std::to_string(step.revision) + "): ";
    std::vector<NodeId> nodes;
    if (conflicts.empty()) message += applicable.message();
    for (std::size_t i = 0; i < conflicts.size(); ++i) {
      nodes.insert(nodes.end(), conflicts[i].nodes.begin(), conflicts[i].nodes.end());
      if (i < kMessageConflicts) {
        if (i > 0) message += "; ";
        message += conflicts[i].message;
      }
    }
    if (conflicts.size() > kMessageConflicts)
      message += "; and " + std::to_string(conflicts.size() - kMessageConflicts) + " more";
    if (conflicts.empty()) nodes = applicable.nodes();
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    return Status::FailedPrecondition(std::move(message))
        .WithReason(undo ? "UNDO_CONFLICT" : "REDO_CONFLICT")
        .WithNodes(std::move(nodes));
  }
  PreparedCommit p;
  p.kind = undo ? PreparedCommit::Kind::kUndo : PreparedCommit::Kind::kRedo;
  p.user = std::string(user);
  p.base_revision = revision_;
  p.revision = revision_ + 1;
  p.edit = std::move(inverse);
  p.op = step.op;
  p.step_revision = step.revision;
  StackEffect pop, push;
  pop.kind = StackEffect::Kind::kPop;
  push.kind = StackEffect::Kind::kPush;
  push.step.revision = p.revision;
  push.step.op = step.op;  // merge key dropped: an undo or redo ends a drag
  push.drops_oldest = to->size() >= options_.max_undo_steps;
  p.undo = undo ? pop : push;
  p.redo = undo ? push : pop;
  return p;
}

StatusOr<PreparedCommit> Document::PrepareUndo(std::string_view user) const {
  return PrepareRevert(user, true);
}
StatusOr<PreparedCommit> Document::PrepareRedo(std::string_view user) const {
  return PrepareRevert(user, false);
}

StatusOr<Committed> Document::Revert(std::string_view user, bool undo) {
  SKL_ASSIGN_OR_RETURN(PreparedCommit p, PrepareRevert(user, undo));
  Committed out;
  out.op = p.op;
  out.step_revision = p.step_revision;
  out.edit = p.edit;
  out.revision = Execute(std::move(p));
  return out;
}

StatusOr<Committed> Document::Undo(std::string_view user) { return Revert(user, true); }
StatusOr<Committed> Document::Redo(std::string_view user) { return Revert(user, false); }

std::vector<Conflict> Document::UndoConflicts(std::string_view user) const {
  const UserHistory* h = History(user);
  if (h == nullptr || h->undo.empty()) return {};
  return ConflictsFor(h->undo.back().edit);
}

std::vector<Conflict> Document::RedoConflicts(std::string_view user) const {
  const UserHistory* h = History(user);
  if (h == nullptr || h->redo.empty()) return {};
  return ConflictsFor(h->redo.back().edit);
}

bool Document::CanUndo(std::string_view user) const {
  const UserHistory* h = History(user);
  return h != nullptr && !h->undo.empty();
}

bool Document::CanRedo(std::string_view user) const {
  const UserHistory* h = History(user);
  return h != nullptr && !h->redo.empty();
}

const UserHistory* Document::History(std::string_view user) const {
  auto it = histories_.find(user);
  return it == histories_.end() ? nullptr : &it->second;
}

std::vector<std::string> Document::Users() const {
  std::vector<std::string> out;
  out.reserve(histories_.size());
  for (const auto& [name, h] : histories_) out.push_back(name);
  return out;
}

std::optional<LastChange> Document::LastChangeOf(NodeId id) const {
  auto it = node_changes_.find(id);
  if (it == node_changes_.end()) return std::nullopt;
  return ToLastChange(it->second);
}

std::optional<LastChange> Document::LastChangeOf(const Link& link) const {
  auto it = link_changes_.find(MakeLink(link.a, link.b));
  if (it == link_changes_.end()) return std::nullopt;
  return ToLastChange(it->second);
}

HistoryData Document::ExportHistory() const {
  HistoryData d = ExportChangeRecords();
  for (const auto& [name, h] : histories_) d.users.emplace(name, h);
  return d;
}

bool Document::TopStepEvicted(std::string_view user, int stack) const {
  const UserHistory* h = History(user);
  if (h == nullptr) return false;
  const std::deque<HistoryStep>& s = stack == 0 ? h->undo : h->redo;
  return !s.empty() && s.back().evicted;
}

Status Document::ReloadTopStep(std::string_view user, int stack, Edit edit) {
  auto it = histories_.find(user);
  std::deque<HistoryStep>* s = nullptr;
  if (it != histories_.end()) s = stack == 0 ? &it->second.undo : &it->second.redo;
  if (s == nullptr || s->empty() || !s->back().evicted)
    return Status::InvalidArgument("no evicted top step to reload").WithReason("BAD_HISTORY");
  history_bytes_bound_ += EditBytes(edit);
  s->back().edit = std::move(edit);
  s->back().evicted = false;
  return Status::Ok();
}

std::size_t Document::HistoryBytes() const {
  std::size_t total = 0;
  for (const auto& [name, h] : histories_)
    for (const std::deque<HistoryStep>* stack : {&h.undo, &h.redo})
      for (const HistoryStep& step : *stack)
        if (!step.evicted) total += EditBytes(step.edit);
  return total;
}

void Document::SetMaxHistoryBytes(std::size_t bytes) {
  options_.max_history_bytes = bytes;
  EnforceHistoryBudget();
}

void Document::EnforceHistoryBudget() {
  if (options_.max_history_bytes == 0) return;
  if (history_bytes_bound_ <= options_.max_history_bytes) return;
  std::size_t total = HistoryBytes();
  history_bytes_bound_ = total;
  if (total <= options_.max_history_bytes) return;
  // Every resident step below a top, oldest first.
  std::vector<HistoryStep*> candidates;
  for (auto& [name, h] : histories_)
    for (std::deque<HistoryStep>* stack : {&h.undo, &h.redo})
      for (std::size_t i = 0; i + 1 < stack->size(); ++i)
        if (!(*stack)[i].evicted) candidates.push_back(&(*stack)[i]);
  std::sort(candidates.begin(), candidates.end(),
            [](const HistoryStep* a, const HistoryStep* b) { return a->revision < b->revision; });
  for (HistoryStep* step : candidates) {
    if (total <= options_.max_history_bytes) break;
    total -= EditBytes(step->edit);
    step->edit = Edit{};  // releases the memory
    step->evicted = true;
  }
  history_bytes_bound_ = total;
}

HistoryData Document::ExportChangeRecords() const {
  HistoryData d;
  d.node_changes.reserve(node_changes_.size());
  for (const auto& [id, r] : node_changes_) d.node_changes.emplace_back(id, ToLastChange(r));
  std::sort(d.node_changes.begin(), d.node_changes.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  d.link_changes.reserve(link_changes_.size());
  for (const auto& [l, r] : link_changes_) d.link_changes.emplace_back(l, ToLastChange(r));
  std::sort(d.link_changes.begin(), d.link_changes.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  return d;
}

Status Document::RestoreHistory(HistoryData data) {
  auto bad = [](std::string what, std::vector<NodeId> nodes = {}) {
    return Status::InvalidArgument("stored history: " + std::move(what))
        .WithReason("BAD_HISTORY")
        .WithNodes(std::move(nodes));
  };
  auto check_revision = [&](std::uint64_t r) { return r >= 1 && r <= revision_; };
  for (const auto& [name, h] : data.users) {
    if (name.empty()) return bad("a user name is empty");
    if (h.last_revision > revision_)
      return bad("the latest commit of " + name + " is beyond revision " +
                 std::to_string(revision_));
    for (const std::deque<HistoryStep>* stack : {&h.undo, &h.redo})
      for (const HistoryStep& s : *stack)
        if (!check_revision(s.revision))
          return bad("a step of " + name + " has revision " + std::to_string(s.revision) +
                     ", outside 1.." + std::to_string(revision_));
  }
  for (const auto& [id, c] : data.node_changes)
    if (c.user.empty() || !check_revision(c.revision))
      return bad("the change record of node " + ToString(id) + " is invalid", {id});
  for (const auto& [l, c] : data.link_changes)
    if (c.user.empty() || !check_revision(c.revision) || !(l.a < l.b))
      return bad("the change record of link " + ToString(l) + " is invalid", {l.a, l.b});

  user_names_.clear();
  user_ids_.clear();
  node_changes_.clear();
  link_changes_.clear();
  node_changes_.reserve(data.node_changes.size());
  for (const auto& [id, c] : data.node_changes)
    node_changes_[id] = Record{c.revision, InternUser(c.user)};
  link_changes_.reserve(data.link_changes.size());
  for (const auto& [l, c] : data.link_changes)
    link_changes_[l] = Record{c.revision, InternUser(c.user)};
  histories_.clear();
  for (auto& [name, h] : data.users) {
    InternUser(name);
    Trim(&h.undo);
    Trim(&h.redo);
    histories_.emplace(name, std::move(h));
  }
  history_bytes_bound_ = HistoryBytes();
  EnforceHistoryBudget();
  return Status::Ok();
}

StatusOr<SelectionStep> Document::Select(std::string_view user, const SelectionRequest& request) {
  SKL_RETURN_IF_ERROR(RequireUser(user));
  auto it = selections_.find(user);
  if (it == selections_.end())
    it = selections_.emplace(std::string(user), Selection(options_.max_undo_steps)).first;
  return it->second.Apply(skeleton_, request);
}

StatusOr<SelectionStep> Document::UndoSelection(std::string_view user) {
  SKL_RETURN_IF_ERROR(RequireUser(user));
  auto it = selections_.find(user);
  if (it == selections_.end())
    return Status::FailedPrecondition("no selection step to undo").WithReason("NOTHING_TO_UNDO");
  return it->second.Undo(skeleton_);
}

StatusOr<SelectionStep> Document::RedoSelection(std::string_view user) {
  SKL_RETURN_IF_ERROR(RequireUser(user));
  auto it = selections_.find(user);
  if (it == selections_.end())
    return Status::FailedPrecondition("no selection step to redo").WithReason("NOTHING_TO_REDO");
  return it->second.Redo(skeleton_);
}

const Selection* Document::FindSelection(std::string_view user) const {
  auto it = selections_.find(user);
  return it == selections_.end() ? nullptr : &it->second;
}

std::map<std::string, SelectionData, std::less<>> Document::ExportSelections() const {
  std::map<std::string, SelectionData, std::less<>> out;
  for (const auto& [name, sel] : selections_) out.emplace(name, sel.ToData());
  return out;
}

Status Document::RestoreSelections(const std::map<std::string, SelectionData, std::less<>>& data) {
  for (const auto& [name, d] : data) SKL_RETURN_IF_ERROR(RequireUser(name));
  selections_.clear();
  for (const auto& [name, d] : data)
    selections_.emplace(name, Selection::FromData(skeleton_, d, options_.max_undo_steps));
  return Status::Ok();
}

}  // namespace skeletonlab
