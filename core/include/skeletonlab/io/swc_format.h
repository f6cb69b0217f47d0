// SWC reader and writer (the neuron-morphology format).
//
// Syntax: one sample per line, `id type x y z radius parent` (model units;
// parent -1, or any negative value, marks a root); `#` starts a comment, on its
// own line or after a sample.
//
// Reading keeps every column: the sample ids as node ids, the type as the
// node's type (graph/annotations.h: 0 undefined, 1 soma, 2 axon, 3 basal and 4
// apical dendrite, ...), positions, radii, and a link from every sample to its
// parent. The comment lines before the first sample are the skeleton's header
// (Skeleton::header): each line's text after its `#`, exactly (without a final
// '\r'), lines joined by '\n'; blank lines are not part of it, nor are the two
// lines the writer adds after it (`# SWC written by SkeletonLab: N samples`,
// `# id type x y z radius parent`). Invalid UTF-8 in it is kept with the bad
// bytes written as `\xNN` (HEADER_ESCAPED), and it is cut at kMaxHeaderBytes
// (HEADER_CUT). Comments after the first sample are not kept
// (COMMENTS_DROPPED).
//
// Real files are repaired and reported: several roots give several
// components (SEVERAL_ROOTS, a note); a parent that is not a sample of the file
// makes the sample a root (MISSING_PARENTS); a repeated id is dropped when the
// line repeats the first sample exactly, otherwise the later sample is kept
// under a new id above every id of the file, linked to its own parent, while
// children of the id stay with the first sample (REPEATED_IDS); zero radii are
// kept (ZERO_RADII, a note); samples listed before their parent are fine
// (UNORDERED_SAMPLES, a note); a sample that is its own parent (SELF_LINKS) and
// values after the seventh column (EXTRA_VALUES) are ignored; a type below 0
// or above 2^32 - 1 is set to 0 (TYPES_CLEARED).
//
// A file of comments only is an empty skeleton (EMPTY), with its header.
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

// The header, `#` + line for each of its lines, then two comment lines of the
// writer's (left out of the header on reading), then one sample per node with
// its id and type, numbers in shortest round-trip form, each component written
// from its smallest id outwards so that parents precede their children: a read
// gives back the ids, types, positions, radii, tree links and header. SWC is a
// forest: links that close loops cannot be written, nor articulation flags,
// tags, locks or the next id; `report` lists what was lost.
std::string WriteSwc(const Skeleton& skeleton, ExportReport* report = nullptr);

}  // namespace skeletonlab
