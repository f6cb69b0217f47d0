// The document: a skeleton, its revision number, every user's undo history and
// selection, and who changed each node last. Committing an edit is the only way
// to change the skeleton (docs/architecture.md, "Layers" and "Undo and
// conflicts").
//
// Revisions. A document starts at the revision it is given (0 for a new or
// imported document). Every Commit, CommitBatch, Undo and Redo that succeeds
// adds 1, including an empty edit (it records no undo step). Every read
// (skeleton(), revision(), histories, selections) reflects the latest revision:
// a batch's intermediate states are never visible between calls.
//
// Authorship. For every node and link an edit touches (the ends of an added or
// removed link count as touched) the document keeps the user and revision of
// the last change. Nodes and links no edit has touched have no record, so a
// freshly imported 1 000 000-node document holds none; a record costs about
// 50 bytes. Records of removed nodes are kept (an undo conflict may have to
// name who removed a node).
//
// Undo and redo (per user). Commit pushes a step (the edit, the revision, the
// op name, the merge key) on the user's undo stack and clears that user's redo
// stack, and only theirs. A commit by the same user with the same non-empty
// merge key as their top step is composed into that step (one drag is one
// step; the step's revision becomes the latest) when that step is the user's
// latest commit and no other commit has touched, since, the nodes the step or
// the new edit touch; otherwise it is a new step. A drag that returns exactly
// to its start composes to nothing and its step disappears.
// Undo reverts the user's top step by committing Inverse(step.edit) as a new
// revision authored by the user (for the revision log: op "undo"; Committed.op
// names the operation it reverted) and moves the step to the redo stack.
// It is allowed when every node and link the step touched still holds the
// values the step left, whoever touched it in between; otherwise it is refused
// with FAILED_PRECONDITION, reason UNDO_CONFLICT, every differing node in
// nodes(), and a message naming who changed each last and at which revision
// ("node 12 was changed by bob at revision 41"). UndoConflicts gives the same
// findings as data. Redo is the same against the values the undo left (op
// "redo", reason REDO_CONFLICT); the redone step is never merged into again. Undo and redo cost
// O(size of the step), never O(document). Undo restores the step's topology as it was, so undoing
// an edit that joined two components separates them again. Each stack keeps at most
// options.max_undo_steps steps (oldest dropped first).
//
// Selections (selection.h) are per user; every committed edit prunes the nodes
// and links it removed from every selection, O(size of the edit) per user.
//
// Persistence. ExportHistory / RestoreHistory and ExportSelections /
// RestoreSelections turn everything beyond the skeleton and revision into
// plain data and back; a document rebuilt from (skeleton, revision, history
// data) behaves exactly as the original did.
//
// Errors: INVALID_ARGUMENT (EMPTY_USER) for an empty user name; Commit passes
// on Apply's errors (FAILED_PRECONDITION STALE, INVALID_ARGUMENT
// MALFORMED_EDIT, ...) and changes nothing; FAILED_PRECONDITION
// NOTHING_TO_UNDO / NOTHING_TO_REDO / UNDO_CONFLICT / REDO_CONFLICT; ABORTED
// (STALE_REVISION) from CheckRevision; batch errors as in batch.h; INVALID_ARGUMENT
// (BAD_HISTORY) from RestoreHistory. A refused call changes nothing.
//
// The caller (the operation) is responsible for the rule that an edit must not
// split a component (edit/connectivity.h); the document applies any edit that
// is applicable, so that import-like and restore-like edits go through it too.
//
// REQUIRES: nothing for any call: users, edits, commands, requests and stored
// data are all checked (a command must be a pure function of the skeleton it
// is given, as every operation is).
//
// Thread-safety: none; the server runs one document's calls one at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "skeletonlab/doc/batch.h"
#include "skeletonlab/doc/history.h"
#include "skeletonlab/doc/selection.h"
#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

struct DocumentOptions {
  // Depth of every user's undo and redo stacks and selection stacks, in steps;
  // the oldest steps are dropped first. At least 1 (0 is taken as 1).
  std::size_t max_undo_steps = 1000;
  // Bytes of undo and redo steps (every user's, estimated from their edits'
  // sizes) held in memory; beyond it the oldest steps' edits are dropped from
  // memory (HistoryStep::evicted), never the top step of a stack, and must be
  // given back (ReloadTopStep) before such a step is reverted. 0: no limit.
  std::size_t max_history_bytes = 0;
};

// An estimate of the memory an edit holds, in bytes.
std::size_t EditBytes(const Edit& e);

// One reason an undo or redo is refused, with who changed the node or link last.
struct Conflict {
  Difference difference;
  std::vector<NodeId> nodes;              // the nodes it names
  std::optional<LastChange> last_change;  // nullopt: no record (touched before any record)
  std::string message;                    // "node 12 was changed by bob at revision 41"
};

// What an undo or redo committed.
struct Committed {
  std::uint64_t revision = 0;       // the new revision
  Edit edit;                        // the effect committed (the change-feed delta)
  std::string op;                   // the name of the operation whose step was reverted
  std::uint64_t step_revision = 0;  // the revision of the step that was undone or redone
};

// How a commit changes one of its user's stacks (for stores that mirror them).
struct StackEffect {
  enum class Kind {
    kNone,        // unchanged
    kPush,        // a step goes on top (the commit's own edit, see below)
    kPop,         // the top step goes
    kReplaceTop,  // the top step is replaced by `step` (a merge)
    kClear,       // every step goes
  };
  Kind kind = Kind::kNone;
  // kPush: the step's revision, op and merge key; its edit is the commit's edit
  // (PreparedCommit::edit), left empty here so that it is not copied.
  // kReplaceTop: the whole step.
  HistoryStep step;
  // kPush on a full stack: the oldest step is dropped to keep the depth.
  bool drops_oldest = false;
};

// A commit computed against the document as it is, not yet applied. The
// server makes it durable first and applies it (Execute) only once the store
// holds it, so that a refused or failed store write leaves the document, its
// stacks and its records exactly as they were.
struct PreparedCommit {
  enum class Kind { kEdit, kUndo, kRedo };
  Kind kind = Kind::kEdit;
  std::string user;
  std::uint64_t base_revision = 0;  // the revision it was prepared against
  std::uint64_t revision = 0;       // the revision it makes (base_revision + 1)
  Edit edit;                        // the effect on the skeleton (the change-feed delta)
  // kEdit: the operation; kUndo / kRedo: the operation of the step reverted.
  std::string op;
  std::string merge_key;            // kEdit only
  std::uint64_t step_revision = 0;  // kUndo / kRedo: the revision of the step reverted
  bool merge = false;               // kEdit: composed into the user's top undo step
  StackEffect undo, redo;           // what it does to the user's stacks
};

// What CommitBatch did (or, with validate_only, would do).
struct BatchCommit {
  std::uint64_t revision = 0;  // the new revision; the current one when not committed
  bool committed = false;
  Edit edit;                      // the composition of the commands' edits
  std::vector<OpReport> reports;  // one per command
};

class Document {
 public:
  explicit Document(Skeleton skeleton = Skeleton(), std::uint64_t revision = 0,
                    DocumentOptions options = {});

  const Skeleton& skeleton() const { return skeleton_; }
  std::uint64_t revision() const { return revision_; }
  const DocumentOptions& options() const { return options_; }

  // ABORTED (reason STALE_REVISION) when the document is not at `expected`.
  Status CheckRevision(std::uint64_t expected) const;

  // --- changing the skeleton ---------------------------------------------------

  // Applies `edit` (atomically) as the next revision authored by `user` and
  // records it as one undo step of `user` (or merges it, see above). Returns the
  // new revision. O(size of the edit).
  StatusOr<std::uint64_t> Commit(std::string_view user, const Edit& edit, std::string_view op,
                                 std::string_view merge_key = {});

  // Runs `commands` one after another against the document's skeleton (each
  // sees the result of the ones before) and commits the composition as one
  // revision and one undo step, or with `validate_only` returns it without
  // committing (the skeleton is left as it was; ids the commands allocated stay
  // consumed when there are several commands, see batch.h). A one-command batch
  // is computed against the skeleton and committed directly, nothing is
  // applied tentatively. On error nothing is committed.
  StatusOr<BatchCommit> CommitBatch(std::string_view user, std::span<const BatchCommand> commands,
                                    std::string_view op, std::string_view merge_key = {},
                                    bool validate_only = false);

  // The two halves of Commit, Undo and Redo: Prepare* checks everything and
  // computes the commit without changing anything (the same refusals as the
  // one-step calls); Execute applies it. O(size of the edit) each.
  // PrepareCommit takes the edit by value: move it in to spare a copy.
  StatusOr<PreparedCommit> PrepareCommit(std::string_view user, Edit edit,
                                         std::string_view op,
                                         std::string_view merge_key = {}) const;
  StatusOr<PreparedCommit> PrepareUndo(std::string_view user) const;
  StatusOr<PreparedCommit> PrepareRedo(std::string_view user) const;
  // Applies a prepared commit; returns the new revision. REQUIRES: `prepared`
  // came from this document's Prepare* and nothing was committed since
  // (checked: a violation aborts, as a broken internal invariant).
  std::uint64_t Execute(PreparedCommit prepared);

  // Reverts the user's latest step as a new revision (see above).
  StatusOr<Committed> Undo(std::string_view user);
  // Re-applies the user's latest undone step as a new revision.
  StatusOr<Committed> Redo(std::string_view user);

  // Why Undo (Redo) would be refused now: empty when it would be allowed or when
  // there is nothing to undo (redo). O(size of the step).
  std::vector<Conflict> UndoConflicts(std::string_view user) const;
  std::vector<Conflict> RedoConflicts(std::string_view user) const;
  bool CanUndo(std::string_view user) const;  // a step exists (it may still conflict)
  bool CanRedo(std::string_view user) const;

  // --- history as data ---------------------------------------------------------

  // The user's stacks, or nullptr when the user has never committed here.
  const UserHistory* History(std::string_view user) const;
  // Users with a history in this document, sorted.
  std::vector<std::string> Users() const;
  // Who changed a node or link last; nullopt when no edit has touched it.
  std::optional<LastChange> LastChangeOf(NodeId id) const;
  std::optional<LastChange> LastChangeOf(const Link& link) const;
  // Number of node and link records (memory accounting).
  std::size_t ChangeRecordCount() const { return node_changes_.size() + link_changes_.size(); }

  // Every user's stacks and every change record, sorted. O(history + records).
  HistoryData ExportHistory() const;
  // The change records only (no stacks), sorted: O(records).
  HistoryData ExportChangeRecords() const;

  // --- history held in memory (DocumentOptions::max_history_bytes) ------------

  // Whether the top step of the user's undo (stack 0) or redo (stack 1) stack
  // has its edit out of memory.
  bool TopStepEvicted(std::string_view user, int stack) const;
  // Gives the top step of that stack its edit back (read from where its owner
  // keeps it). INVALID_ARGUMENT (BAD_HISTORY) when there is no such step or it
  // is not evicted.
  Status ReloadTopStep(std::string_view user, int stack, Edit edit);
  // Bytes of the steps' edits held in memory now.
  std::size_t HistoryBytes() const;
  // Changes DocumentOptions::max_history_bytes (and evicts to fit at once).
  void SetMaxHistoryBytes(std::size_t bytes);
  // Replaces the history with stored data (as produced by ExportHistory for
  // this skeleton and revision). INVALID_ARGUMENT (BAD_HISTORY) when a user name
  // is empty or a revision is 0 or beyond revision(); stacks deeper than
  // max_undo_steps keep their newest steps. Nothing changes on error.
  Status RestoreHistory(HistoryData data);

  // --- selection (per user) ------------------------------------------------------

  StatusOr<SelectionStep> Select(std::string_view user, const SelectionRequest& request);
  StatusOr<SelectionStep> UndoSelection(std::string_view user);
  StatusOr<SelectionStep> RedoSelection(std::string_view user);
  // The user's selection, or nullptr when they have never selected here.
  const Selection* FindSelection(std::string_view user) const;
  std::map<std::string, SelectionData, std::less<>> ExportSelections() const;
  // Replaces every selection; nodes and links the skeleton no longer has are
  // dropped. INVALID_ARGUMENT (EMPTY_USER) for an empty user name.
  Status RestoreSelections(const std::map<std::string, SelectionData, std::less<>>& data);

 private:
  struct Record {
    std::uint64_t revision = 0;
    std::uint32_t user = 0;  // index into user_names_
  };

  std::uint32_t InternUser(std::string_view user);
  LastChange ToLastChange(const Record& r) const { return {user_names_[r.user], r.revision}; }
  // Whether `edit` by `history`'s user merges into their top step.
  bool CanMerge(const UserHistory& history, const Edit& edit, std::string_view merge_key) const;
  // After a successful Apply: next revision, records, selection pruning.
  void RecordApplied(std::string_view user, const Edit& applied);
  // Applies one stack effect of an executed commit; `edit` is the commit's
  // edit (moved into a pushed step).
  void ApplyStackEffect(std::deque<HistoryStep>* stack, StackEffect effect, Edit* edit);
  std::vector<Conflict> ConflictsFor(const Edit& step) const;
  StatusOr<PreparedCommit> PrepareRevert(std::string_view user, bool undo) const;
  StatusOr<Committed> Revert(std::string_view user, bool undo);
  void Trim(std::deque<HistoryStep>* stack) const;
  // Drops the oldest steps' edits from memory until the history fits in
  // options_.max_history_bytes (the top of every stack stays). O(1) while
  // history_bytes_bound_ says the history fits; else O(steps).
  void EnforceHistoryBudget();

  Skeleton skeleton_;
  std::uint64_t revision_ = 0;
  DocumentOptions options_;

  std::vector<std::string> user_names_;
  std::map<std::string, std::uint32_t, std::less<>> user_ids_;
  std::unordered_map<NodeId, Record> node_changes_;
  std::unordered_map<Link, Record, LinkHash> link_changes_;
  std::map<std::string, UserHistory, std::less<>> histories_;
  // An upper bound of HistoryBytes(): exact after EnforceHistoryBudget
  // counted, raised by every edit that enters a stack, never lowered by
  // pops and trims (which only shrink the history). It spares a commit the
  // walk over every step while the history is well within its budget.
  std::size_t history_bytes_bound_ = 0;
  std::map<std::string, Selection, std::less<>> selections_;
};

}  // namespace skeletonlab
