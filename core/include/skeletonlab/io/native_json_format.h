// The native document format: lossless JSON.
//
//   {"format":"skeletonlab","version":1,"name":"...","next_id":42,
//    "header":"line 1\nline 2",                        // absent when empty
//    "nodes":[{"id":0,"x":0,"y":0,"z":0,"r":0.5,"articulation":false,
//              "type":1,"locked":true,"tags":["ends","to check"]},...],
//                     // type, locked and tags absent when 0 / false / empty
//    "links":[[0,1],...],
//    "comments":[{"id":1,"author":"ann","text":"...","resolved":false,
//                 "anchor":{"kind":"node","node":5},   // or {"kind":"branch","link":[3,5]}
//                                                     // or {"kind":"document"}
//                 "position":[x,y,z],                  // or null (also for a non-finite one)
//                 "time_ms":1700000000000},...]}
//
// Coordinates and radii in model units, written in shortest round-trip form,
// so a write and a read give back exactly the same skeleton: ids, values,
// articulation flags, types, tags, locks, links, next_id (an id given once is
// never given again after a reload) and the header, plus the document's name
// and review comments.
//
// Reading accepts members in any order and skips unknown ones
// (IGNORED_FIELDS). "format" ("skeletonlab") and "nodes" are required; "links"
// may be absent (no links), "next_id" too (then one above the largest id), and
// a node's "type", "tags" and "locked" (0, none, false). Repeated tags of a
// node are merged. Repairs, each reported: links to missing nodes, self-links
// and repeated links are dropped; articulation flags on nodes that are not
// joints are cleared; a next_id not above every id is raised; a header longer
// than kMaxHeaderBytes is cut (HEADER_CUT).
//
// Errors: INVALID_ARGUMENT with the 1-based line for an empty file, malformed
// JSON (PARSE_ERROR), a missing or wrong "format", a "version" other than 1,
// a node without id/x/y/z/r, a type above 2^32 - 1 (PARSE_ERROR), non-finite
// numbers (NON_FINITE), a negative radius (NEGATIVE_RADIUS), a tag that is not
// valid (BAD_TAG: ValidateTag, graph/annotations.h) or more than
// kMaxTagsPerNode tags on a node (BAD_TAG), a repeated node id (DUPLICATE_ID)
// or a name, header, comment author or comment text that is not valid UTF-8
// (BAD_UTF8, naming it); RESOURCE_EXHAUSTED (IDS_EXHAUSTED) with the line for a
// node id not below 2^62 or a "next_id" above it (graph/ids.h: kNodeIdLimit).
#pragma once

#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

StatusOr<ImportResult> ReadNativeJson(std::string_view content);

// The document: one node per line, links in increasing order. `extras`
// (optional) gives the name and the comments. Holds everything (annotations
// and header included); `report` gets the counts.
std::string WriteNativeJson(const Skeleton& skeleton, const DocumentExtras* extras = nullptr,
                            ExportReport* report = nullptr);

}  // namespace skeletonlab
