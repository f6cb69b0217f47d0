// Skeleton file formats (docs/architecture.md, "Formats"): their names, file
// extensions, and detection of a file's format from its content and its name.
//
//   skel       Livesu `.skel`: header line, node count, `id x y z r valence n1 .. nk`.
//   cg         Tagliasacchi `.cg`: `# D:3 NV:n NE:m`, `v x y z`, `e a b` (1-based;
//              a 0-based dialect is inferred). No radii.
//   cgr        the `.cg` variant whose `v` lines carry a radius: `v x y z r`.
//   cskel      Dey & Sun `.cskel`: `nv ne`, `x y z` lines, `a b f f f k i1 .. ik`
//              records (0-based). No radii.
//   polylines  CGAL polylines: `n x1 y1 z1 .. xn yn zn` per line; points shared
//              between polylines are welded by coordinate. No radii.
//   swc        SWC: `id type x y z radius parent`, `#` comments (the leading ones
//              are the header), parent -1 = root. Keeps types; no tags or locks.
//   obj        OBJ polyline: `v x y z` and `l i j ..` lines (1-based). No radii.
//   json       the native, lossless document (ids, radii, flags, types, tags,
//              locks, next id, header, name, comments).
#pragma once

#include <optional>
#include <string_view>

#include "skeletonlab/status.h"

namespace skeletonlab {

enum class SkeletonFormat {
  kSkel,
  kCg,
  kCgr,
  kCskel,
  kPolylines,
  kSwc,
  kObj,
  kNativeJson,
};

inline constexpr SkeletonFormat kAllSkeletonFormats[] = {
    SkeletonFormat::kSkel,  SkeletonFormat::kCg,         SkeletonFormat::kCgr,
    SkeletonFormat::kCskel, SkeletonFormat::kPolylines,  SkeletonFormat::kSwc,
    SkeletonFormat::kObj,   SkeletonFormat::kNativeJson,
};

// The short name used by the CLI's `--format` and in reports: "skel", "cg",
// "cgr", "cskel", "polylines", "swc", "obj", "json".
std::string_view FormatName(SkeletonFormat format);

// The usual file extension, with its dot: ".skel", ".cg", ".cgr", ".cskel",
// ".polylines.txt", ".swc", ".obj", ".json".
std::string_view FormatExtension(SkeletonFormat format);

// The format named `name`, case-insensitive: a FormatName() or an extension with
// or without its dot ("SKEL", ".cgr", "polylines.txt", "cgal"). nullopt when
// unknown.
std::optional<SkeletonFormat> FormatFromName(std::string_view name);

// The format a file name's extension stands for (case-insensitive; the last
// path component only; ".polylines.txt" and ".cgal" are CGAL polylines, a plain
// ".txt" is nothing). nullopt when the extension is unknown or missing.
std::optional<SkeletonFormat> FormatFromFileName(std::string_view file_name);

// Which formats a Skeleton can be written to in full: `.skel` and native JSON
// keep ids, radii, articulation flags, types, tags, locks, the next id and the
// header; the others report what they lose.
bool FormatIsLossless(SkeletonFormat format);

}  // namespace skeletonlab
