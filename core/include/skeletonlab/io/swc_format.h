// SWC reader and writer (the neuron-morphology format).
//
// Syntax: one sample per line, `id type x y z radius parent` (model units;
// parent -1, or any negative value, marks a root); `#` starts a comment, on its
// own line or after a sample.
//
// Reading keeps the sample ids as node ids and links every sample to its
// parent. Real files are repaired and reported: several roots give several
// components (SEVERAL_ROOTS, a note); a parent that is not a sample of the file
// makes the sample a root (MISSING_PARENTS); a repeated id is dropped when the
// line repeats the first sample exactly, otherwise the later sample is kept
// under a new id above every id of the file, linked to its own parent, while
// children of the id stay with the first sample (REPEATED_IDS); zero radii are
// kept (ZERO_RADII, a note); samples listed before their parent are fine
// (UNORDERED_SAMPLES, a note); a sample that is its own parent (SELF_LINKS) and
// values after the seventh column (EXTRA_VALUES) are ignored. The type column is
// not kept (IGNORED_FIELDS when any sample has a type other than 0).
//
// A file of comments only is an empty skeleton (EMPTY).
//
// Errors: INVALID_ARGUMENT with the 1-based line for an empty file, fewer than
// seven values, non-numeric or non-finite values, a negative radius or id;
// RESOURCE_EXHAUSTED (IDS_EXHAUSTED) with the line for a sample id, or the new
// id of a repeated one, not below 2^62 (graph/ids.h).
#pragma once

#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

StatusOr<ImportResult> ReadSwc(std::string_view content);

// One sample per node (type 0, "undefined"), ids kept, each component written
// from its smallest id outwards so that parents precede their children. SWC is
// a forest: links that close loops cannot be written, nor articulation flags
// nor the next id; `report` lists what was lost.
std::string WriteSwc(const Skeleton& skeleton, ExportReport* report = nullptr);

}  // namespace skeletonlab
