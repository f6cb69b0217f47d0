// What every operation returns: the edit and a report.
//
// The report is uniform across operations so that the server, the CLI (`apply
// ... --json` prints it) and Python carry it without per-operation code: a
// one-line summary, the nodes and branches it is about, and named figures.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "skeletonlab/edit/edit.h"

namespace skeletonlab {

struct OpReport {
  std::string summary;  // one line for people, e.g. "removed 3 spurious branches"
  // Nodes the report is about, e.g. those `recenter` found no answer for.
  std::vector<NodeId> nodes;
  // Branch references, e.g. the branches `remove-spurious` removed (as they were
  // named before the operation).
  std::vector<Link> branches;
  // Named figures in snake_case, e.g. {"removed_branches", 3}, {"max_shift", 0.02}.
  std::vector<std::pair<std::string, double>> values;
  // Nodes an automatic operation left as they are because they are protected
  // (locked, or of a protected type) where it would have changed them.
  std::vector<NodeId> kept;

  bool empty() const {
    return summary.empty() && nodes.empty() && branches.empty() && values.empty() &&
           kept.empty();
  }
};

struct OpResult {
  Edit edit;
  OpReport report;
};

}  // namespace skeletonlab
