// Reading and writing skeletons in any format of docs/architecture.md
// ("Formats"): format detection, and one entry point that dispatches to the
// format's reader or writer (io/skel_format.h, io/cg_format.h,
// io/cskel_format.h, io/polylines_format.h, io/swc_format.h, io/obj_format.h,
// io/native_json_format.h, whose headers describe each format and its repairs).
//
// Every import returns the skeleton and an ImportReport (counts, components,
// everything dropped or repaired); every export an ExportReport (what the
// format could not hold). Imports never half-succeed: on any error nothing is
// returned but the Status, INVALID_ARGUMENT with the 1-based line (reason
// EMPTY_FILE, PARSE_ERROR, NON_FINITE, NEGATIVE_RADIUS, COUNT_MISMATCH,
// TRUNCATED, DUPLICATE_ID, UNKNOWN_FORMAT, BAD_OPTION, or BAD_UTF8 for text the
// document would keep), or RESOURCE_EXHAUSTED with the line (IDS_EXHAUSTED)
// when a node id the file gives is not below kNodeIdLimit (2^62, graph/ids.h)
// or its recorded next id is above it: every id of an imported skeleton is
// below the limit and its next_id() at most the limit.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/format.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

// The format the content shows, from its first lines (and, to tell `.cg` from
// OBJ, whether `e` or `l` lines follow): nullopt when it matches none
// clearly. Cost: O(first lines), plus one scan of the text for `v`-first files.
std::optional<SkeletonFormat> SniffFormat(std::string_view content);

// The file's format. The name's extension decides when the content agrees or
// shows nothing clear (`.cg` and `.cgr` agree with each other); content that
// clearly belongs to another format wins over the name (ReadSkeleton then
// reports FORMAT_FROM_CONTENT). INVALID_ARGUMENT (UNKNOWN_FORMAT, line 1) when
// neither tells; EMPTY_FILE for blank content.
StatusOr<SkeletonFormat> DetectFormat(std::string_view content, std::string_view file_name);

// Reads a skeleton in options.format, or in the detected format when unset.
// `file_name` (optional) helps detection and is not opened.
// INVALID_ARGUMENT: see above; BAD_OPTION for a negative or non-finite weld
// tolerance.
StatusOr<ImportResult> ReadSkeleton(std::string_view content, const ImportOptions& options = {},
                                    std::string_view file_name = {});

// Reads the file at `path`. NOT_FOUND when it does not exist, INVALID_ARGUMENT
// (EMPTY_FILE) when it is empty, PERMISSION_DENIED when it cannot be opened;
// otherwise as ReadSkeleton.
StatusOr<ImportResult> ReadSkeletonFile(const std::string& path, const ImportOptions& options = {});

// The skeleton as the text of `format`. `extras` (name, comments) is written by
// the native format only (other formats report "comments" as lost when there
// are any); `report`, when given, receives the counts and what was lost.
std::string WriteSkeleton(const Skeleton& skeleton, SkeletonFormat format,
                          ExportReport* report = nullptr, const DocumentExtras* extras = nullptr);

// Writes the file at `path` atomically, in `format` or, when unset, the format
// its extension names (INVALID_ARGUMENT when it names none). Errors of the
// file system: see WriteTextFile (io/file.h).
Status WriteSkeletonFile(const Skeleton& skeleton, const std::string& path,
                         std::optional<SkeletonFormat> format = std::nullopt,
                         ExportReport* report = nullptr, const DocumentExtras* extras = nullptr);

}  // namespace skeletonlab
