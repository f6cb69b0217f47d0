// UndoStackMirror: where one document's undo and redo steps are kept in the
// store, beside the document's own stacks (core Document), so that a commit
// writes only the stored steps its stack effects change, and a step whose edit
// memory dropped (DocumentOptions::max_history_bytes) can be read back.
//
// Rows. The store keeps each step as a row of its user's undo (stack 0) or
// redo (1) stack, numbered by a seq unique in the document; a stack's rows by
// seq are its steps, oldest first. When a full stack drops its oldest step,
// that step's row becomes stale instead of being deleted at once: stale rows
// go in bulk (one StackChange::kDeleteThrough per kStaleRows dropped steps
// instead of one deletion per commit), and a loader keeps only a stack's
// newest steps (Document::RestoreHistory), so the stale rows are the oldest.
// A pop deletes a stack's stale rows at once: the stack is no longer full,
// and a loader keeping the newest rows up to the depth would take them for
// live ones.
//
// A commit's changes are computed without changing the rows (Mirror), written
// with the commit and applied to the rows (Adopt) only once the commit is
// durable: a refused or failed store write leaves the mirror as it was.
//
// Thread-safety: none; the document's command sequence owns it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/doc/document.h"
#include "skeletonlab/status.h"
#include "store/store.h"

namespace skeletonlab::server {

class UndoStackMirror {
 public:
  static constexpr std::size_t kStaleRows = 64;

  struct Rows {
    std::deque<std::uint64_t> seqs;  // oldest first
    std::size_t stale = 0;           // the first `stale` seqs
  };
  // What a commit's stack effects do to one user's rows, until adopted: a few
  // steps, so that a commit never copies a long stack.
  class Pending {
   private:
    friend class UndoStackMirror;
    struct Step {
      enum class Kind { kClear, kPopBack, kEraseFront, kPushBack, kSetStale };
      int stack;
      Kind kind;
      std::uint64_t value;  // kEraseFront: how many; kPushBack: the seq; kSetStale: the count
    };
    std::string user_;
    std::vector<Step> steps_;
    std::uint64_t next_seq_ = 1;
  };
  // Takes the stored stacks (Store::LoadDocument): their steps go to
  // `history` (HistoryData::users, for Document::RestoreHistory), their rows
  // here. DATA_LOSS for an unreadable step.
  Status Load(const std::vector<StoredStack>& stacks, HistoryData* history);
  // Once `doc` restored that history: each stack's rows beyond its depth in
  // `doc` (the oldest ones) are stale.
  void MarkStale(const Document& doc);

  // The store changes for `commit`'s effects on its user's stacks, appended
  // to `out`, and the rows after them (see Adopt). `delta_blob` is
  // DeltaBlob(commit.edit) (store/record_codec.h): a pushed step is the
  // commit's edit. Changes nothing here.
  Pending Mirror(const PreparedCommit& commit, std::string_view delta_blob,
                 std::vector<StackChange>* out) const;
  // Adopts the rows of a commit that is durable. REQUIRES: `pending` came from
  // Mirror, and nothing was adopted since.
  void Adopt(Pending pending);

  // The seq of the top step of `user`'s undo (0) or redo (1) stack; nullopt
  // when the stack has no live row.
  std::optional<std::uint64_t> TopSeq(const std::string& user, int stack) const;

  // For checks and tests: the seqs of a stack's live rows, oldest first; the
  // number of stale rows below them; the seq the next stored step gets.
  std::vector<std::uint64_t> LiveSeqs(const std::string& user, int stack) const;
  std::size_t StaleRows(const std::string& user, int stack) const;
  std::uint64_t next_seq() const { return next_seq_; }

 private:
  struct Stacks {
    Rows undo, redo;
  };

  // The changes mirroring one stack effect on `rows` (as they are before
  // it): the store's in `out`, the rows' in `steps`; `edit_delta` is the
  // commit's edit, serialized.
  static void MirrorEffect(const std::string& user, int stack, const StackEffect& effect,
                           std::string_view edit_delta, const Rows& rows, std::uint64_t* next_seq,
                           std::vector<StackChange>* out, std::vector<Pending::Step>* steps);
  const Rows* Find(const std::string& user, int stack) const;

  std::map<std::string, Stacks> users_;
  std::uint64_t next_seq_ = 1;
};

}  // namespace skeletonlab::server
