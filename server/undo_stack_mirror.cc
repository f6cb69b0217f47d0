#include "undo_stack_mirror.h"

#include <algorithm>
#include <utility>

#include "store/record_codec.h"

namespace skeletonlab::server {

Status UndoStackMirror::Load(const std::vector<StoredStack>& stacks, HistoryData* history) {
  for (const StoredStack& st : stacks) {
    UserHistory& h = history->users[st.user];
    Stacks& m = users_[st.user];
    for (const auto& [seq, blob] : st.steps) {
      SKL_ASSIGN_OR_RETURN(HistoryStep step, ParseStep(blob));
      h.last_revision = std::max(h.last_revision, step.revision);
      (st.stack == 0 ? h.undo : h.redo).push_back(std::move(step));
      (st.stack == 0 ? m.undo : m.redo).seqs.push_back(seq);
      next_seq_ = std::max(next_seq_, seq + 1);
    }
  }
  return Status::Ok();
}

void UndoStackMirror::MarkStale(const Document& doc) {
  for (auto& [user, m] : users_) {
    const UserHistory* h = doc.History(user);
    std::size_t undo = h ? h->undo.size() : 0, redo = h ? h->redo.size() : 0;
    m.undo.stale = m.undo.seqs.size() > undo ? m.undo.seqs.size() - undo : 0;
    m.redo.stale = m.redo.seqs.size() > redo ? m.redo.seqs.size() - redo : 0;
  }
}

UndoStackMirror::Pending UndoStackMirror::Mirror(const PreparedCommit& commit,
                                                 std::string_view delta_blob,
                                                 std::vector<StackChange>* out) const {
  Pending p;
  p.user_ = commit.user;
  static const Stacks kNone;
  auto it = users_.find(commit.user);
  const Stacks& rows = it != users_.end() ? it->second : kNone;
  p.next_seq_ = next_seq_;
  MirrorEffect(commit.user, 0, commit.undo, delta_blob, rows.undo, &p.next_seq_, out, &p.steps_);
  MirrorEffect(commit.user, 1, commit.redo, delta_blob, rows.redo, &p.next_seq_, out, &p.steps_);
  return p;
}

void UndoStackMirror::Adopt(Pending pending) {
  Stacks& m = users_[pending.user_];
  for (const Pending::Step& s : pending.steps_) {
    Rows& rows = s.stack == 0 ? m.undo : m.redo;
    switch (s.kind) {
      case Pending::Step::Kind::kClear:
        rows.seqs.clear();
        rows.stale = 0;
        break;
      case Pending::Step::Kind::kPopBack:
        rows.seqs.pop_back();
        break;
      case Pending::Step::Kind::kEraseFront:
        rows.seqs.erase(rows.seqs.begin(),
                        rows.seqs.begin() + static_cast<std::ptrdiff_t>(s.value));
        break;
      case Pending::Step::Kind::kPushBack:
        rows.seqs.push_back(s.value);
        break;
      case Pending::Step::Kind::kSetStale:
        rows.stale = static_cast<std::size_t>(s.value);
        break;
    }
  }
  next_seq_ = pending.next_seq_;
}

void UndoStackMirror::MirrorEffect(const std::string& user, int stack, const StackEffect& effect,
                                   std::string_view edit_delta, const Rows& rows,
                                   std::uint64_t* next_seq, std::vector<StackChange>* out,
                                   std::vector<Pending::Step>* steps) {
  using Step = Pending::Step;
  const std::deque<std::uint64_t>& seqs = rows.seqs;
  const bool has_live = seqs.size() > rows.stale;
  switch (effect.kind) {
    case StackEffect::Kind::kNone:
      return;
    case StackEffect::Kind::kClear:
      if (!seqs.empty()) out->push_back({StackChange::Kind::kClear, user, stack, 0, {}});
      steps->push_back({stack, Step::Kind::kClear, 0});
      return;
    case StackEffect::Kind::kPop:
      if (!has_live) return;
      out->push_back({StackChange::Kind::kDelete, user, stack, seqs.back(), {}});
      steps->push_back({stack, Step::Kind::kPopBack, 0});
      // The stack is no longer full: its stale rows go now, or a loader that
      // keeps the newest rows up to the depth would count them as live.
      if (rows.stale > 0) {
        out->push_back({StackChange::Kind::kDeleteThrough, user, stack, seqs[rows.stale - 1], {}});
        steps->push_back({stack, Step::Kind::kEraseFront, rows.stale});
        steps->push_back({stack, Step::Kind::kSetStale, 0});
      }
      return;
    case StackEffect::Kind::kReplaceTop:
      if (!has_live) return;
      out->push_back({StackChange::Kind::kPut, user, stack, seqs.back(),
                      StepBlob(effect.step, effect.step.edit)});
      return;
    case StackEffect::Kind::kPush: {
      // On a full stack the oldest step is dropped: its row becomes stale, and
      // stale rows go in bulk (one page write per kStaleRows edits instead of
      // one per edit); a loader keeps only the newest steps.
      if (effect.drops_oldest && has_live) {
        std::size_t stale = rows.stale + 1;
        if (stale >= kStaleRows) {
          out->push_back({StackChange::Kind::kDeleteThrough, user, stack, seqs[stale - 1], {}});
          steps->push_back({stack, Step::Kind::kEraseFront, stale});
          stale = 0;
        }
        steps->push_back({stack, Step::Kind::kSetStale, stale});
      }
      std::uint64_t seq = (*next_seq)++;
      steps->push_back({stack, Step::Kind::kPushBack, seq});
      out->push_back(
          {StackChange::Kind::kPut, user, stack, seq, StepBlob(effect.step, edit_delta)});
      return;
    }
  }
}

const UndoStackMirror::Rows* UndoStackMirror::Find(const std::string& user, int stack) const {
  auto it = users_.find(user);
  if (it == users_.end()) return nullptr;
  return stack == 0 ? &it->second.undo : &it->second.redo;
}

std::optional<std::uint64_t> UndoStackMirror::TopSeq(const std::string& user, int stack) const {
  const Rows* rows = Find(user, stack);
  if (rows == nullptr || rows->seqs.size() <= rows->stale) return std::nullopt;
  return rows->seqs.back();
}

std::vector<std::uint64_t> UndoStackMirror::LiveSeqs(const std::string& user, int stack) const {
  const Rows* rows = Find(user, stack);
  if (rows == nullptr) return {};
  return {rows->seqs.begin() + static_cast<std::ptrdiff_t>(rows->stale), rows->seqs.end()};
}

std::size_t UndoStackMirror::StaleRows(const std::string& user, int stack) const {
  const Rows* rows = Find(user, stack);
  return rows == nullptr ? 0 : rows->stale;
}

}  // namespace skeletonlab::server
