// Batches: several commands, each computed against the result of the ones
// before it, committed as one edit (one revision, one undo step).
//
// A command is a function from the working skeleton to an operation's result
// (ops/op_result.h); the server binds each operation's parameters into one.
// RunBatch runs them in order on a skeleton, applying each command's edit
// before computing the next, and composes the edits (edit.h's Compose).
//
// How a batch avoids copying the skeleton: the commands run on the skeleton
// itself (the document's, for Document::CommitBatch). Each command's edit is
// applied tentatively; when a command fails, the edits applied so far are
// rolled back with their inverses, newest first, which restores every node and
// link exactly at a cost of O(size of the applied edits). A one-command batch
// needs no tentative step at all (Document::CommitBatch computes its edit and
// commits it directly). The one thing a rollback cannot give back is node ids:
// ids a rolled-back command allocated stay consumed (next_id() never goes back),
// as a database sequence is not rolled back with its transaction.
//
// Errors: INVALID_ARGUMENT (reason EMPTY_BATCH) for no commands; otherwise the
// status of the first command that fails, or of the Apply of its edit, with
// "command i: " (0-based) in front of its message and its code, reason, nodes
// and line kept. A command that throws is rolled back too and reported as
// INTERNAL.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

// One command: computes its result against the working skeleton (a pure
// function of it, as every operation is).
using BatchCommand = std::function<StatusOr<OpResult>(const Skeleton&)>;

struct BatchResult {
  Edit edit;                      // the composition of every command's edit
  std::vector<OpReport> reports;  // one per command, in order
};

// Runs `commands` in order on `*working`. On success `*working` holds the
// result of the last one and the returned edit is the composition, so that
// Apply(Inverse(result.edit)) brings `*working` back to where it started. On
// failure `*working` holds exactly its original nodes and links again.
// Cost: the commands' own costs plus O(total edit size * log k) for k commands
// (the edits are composed pairwise, as a balanced tree).
// REQUIRES: working != nullptr.
StatusOr<BatchResult> RunBatch(Skeleton* working, std::span<const BatchCommand> commands);

// Runs one command against `s`: INVALID_ARGUMENT (EMPTY_COMMAND) for an empty
// function, INTERNAL for an exception escaping it, RESOURCE_EXHAUSTED
// (IDS_EXHAUSTED) when its edit would give an id past kNodeIdLimit (see
// CheckIdRoom in edit.h), FAILED_PRECONDITION (NODE_LOCKED) when its edit
// would move, resize or remove a locked node (CheckLocks), else its own result.
StatusOr<OpResult> RunCommand(const BatchCommand& command, const Skeleton& s);

// A command's error in a batch of `count`, keeping its details: prefixed
// "command i of n: " (counting from 1) when the batch has several commands;
// unchanged for a single command, whose caller knows which one it sent.
Status CommandError(std::size_t index, std::size_t count, const Status& error);

}  // namespace skeletonlab
