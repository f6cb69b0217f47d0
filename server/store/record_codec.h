// The blobs the server keeps in the store (store.h), to and from the in-memory
// records: deltas (skeletonlab.v1.Delta) and the server's own records
// (records.proto): undo steps, selections and snapshots with their authorship
// records. Every store keeps these same bytes.
//
// A Parse* of a blob that is not the message it should be is DATA_LOSS.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "skeletonlab/doc/history.h"
#include "skeletonlab/doc/selection.h"
#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab::server {

// A serialized skeletonlab.v1.Delta (RevisionRow::delta).
std::string DeltaBlob(const Edit& edit);
StatusOr<Edit> ParseDelta(const std::string& blob);

// A stored undo or redo step (StoredStep): the revision, op and merge key of
// `meta` (its own edit is not read) and the effect `edit`.
std::string StepBlob(const HistoryStep& meta, const Edit& edit);
// The same bytes, with the effect given as an already serialized delta
// (DeltaBlob of the edit): a commit's pushed step reuses its delta.
std::string StepBlob(const HistoryStep& meta, std::string_view delta_blob);
StatusOr<HistoryStep> ParseStep(const std::string& blob);

// One user's selection with its own undo and redo (StoredSelection).
std::string SelectionBlob(const SelectionData& selection);
StatusOr<SelectionData> ParseSelection(const std::string& blob);

// A document at one revision (StoredSnapshot): the skeleton, and who changed
// each node and link last.
struct SnapshotRecord {
  Skeleton skeleton;
  // As stored, records naming an unknown user left out.
  std::vector<std::pair<NodeId, LastChange>> node_changes;
  std::vector<std::pair<Link, LastChange>> link_changes;
};
// `records` gives the authorship records (HistoryData::node_changes and
// link_changes, e.g. Document::ExportChangeRecords; its stacks are not read).
std::string SnapshotBlob(const Skeleton& skeleton, const HistoryData& records);
// `what` names the snapshot in the error ("<what> is unreadable"); the
// skeleton's own errors come from FromProto (convert/convert.h).
StatusOr<SnapshotRecord> ParseSnapshot(const std::string& blob,
                                       std::string_view what = "a snapshot");
// The skeleton only.
StatusOr<Skeleton> ParseSnapshotSkeleton(const std::string& blob,
                                         std::string_view what = "a snapshot");

}  // namespace skeletonlab::server
