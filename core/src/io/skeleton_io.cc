#include "skeletonlab/io/skeleton_io.h"

#include <cmath>
#include <vector>

#include "io/text_scan.h"
#include "skeletonlab/io/cg_format.h"
#include "skeletonlab/io/cskel_format.h"
#include "skeletonlab/io/file.h"
#include "skeletonlab/io/native_json_format.h"
#include "skeletonlab/io/obj_format.h"
#include "skeletonlab/io/polylines_format.h"
#include "skeletonlab/io/skel_format.h"
#include "skeletonlab/io/swc_format.h"

namespace skeletonlab {
namespace {

using namespace io_internal;

std::vector<std::string_view> SplitTokens(std::string_view line, std::size_t max = 64) {
  std::vector<std::string_view> out;
  Tokens t(line);
  std::string_view tok;
  while (out.size() < max && t.Next(&tok)) out.push_back(tok);
  return out;
}

bool IsNumber(std::string_view tok) {
  double d;
  return ParseDouble(tok, &d) == NumberResult::kOk;
}
bool IsInteger(std::string_view tok) {
  std::int64_t v;
  return ParseInt64(tok, &v) == NumberResult::kOk;
}
bool AllNumbers(const std::vector<std::string_view>& toks) {
  for (std::string_view t : toks)
    if (!IsNumber(t)) return false;
  return !toks.empty();
}

// A data line without a trailing `# comment` (SWC allows them).
std::string_view WithoutComment(std::string_view line) {
  std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : Trim(line.substr(0, hash));
}

bool Compatible(SkeletonFormat a, SkeletonFormat b) {
  auto family = [](SkeletonFormat f) {
    return f == SkeletonFormat::kCgr ? SkeletonFormat::kCg : f;
  };
  return family(a) == family(b);
}

bool LooksLikeSwcLine(const std::vector<std::string_view>& t) {
  return t.size() == 7 && IsInteger(t[0]) && IsInteger(t[1]) && IsNumber(t[2]) && IsNumber(t[3]) &&
         IsNumber(t[4]) && IsNumber(t[5]) && IsInteger(t[6]);
}

bool LooksLikePolylineLine(const std::vector<std::string_view>& t) {
  std::int64_t n;
  if (t.empty() || ParseInt64(t[0], &n) != NumberResult::kOk || n < 1) return false;
  // `n` then 3n coordinates (64 tokens: SplitTokens cut a longer line); 3n + 1
  // is not computed, so a huge n cannot overflow.
  std::int64_t fields = static_cast<std::int64_t>(t.size());
  return t.size() == 64 ? n >= 21 && AllNumbers(t)
                        : (fields - 1) % 3 == 0 && n == (fields - 1) / 3 && AllNumbers(t);
}

}  // namespace

std::optional<SkeletonFormat> SniffFormat(std::string_view content) {
  content = StripUtf8Bom(content);
  std::size_t first = content.find_first_not_of(" \t\r\n\v\f");
  if (first == std::string_view::npos) return std::nullopt;
  if (content[first] == '{') return SkeletonFormat::kNativeJson;

  // The first non-blank lines, and the first lines that are not comments
  // (SWC files often open with a long comment block).
  std::vector<std::string_view> lines, data;
  LineReader reader(content);
  std::string_view line;
  while (data.size() < 8 && reader.line_number() < 400 && reader.NextNonBlank(&line)) {
    std::string_view t = Trim(line);
    if (lines.size() < 8) lines.push_back(t);
    if (t[0] != '#') data.push_back(WithoutComment(t));
  }
  if (lines.empty()) return std::nullopt;
  if (lines[0][0] == '#' && lines[0].find("NV:") != std::string_view::npos)
    return SkeletonFormat::kCg;

  // .skel: a non-numeric header, then the count, then node records.
  auto is_skel_record = [](std::string_view l) {
    std::vector<std::string_view> t = SplitTokens(l);
    std::int64_t valence;
    return t.size() >= 6 && AllNumbers(t) && ParseInt64(t[5], &valence) == NumberResult::kOk &&
           valence >= 0 && static_cast<std::int64_t>(t.size()) == 6 + valence;
  };
  if (lines.size() >= 2 && !IsNumber(SplitTokens(lines[0], 1)[0]) && lines[0][0] != '#') {
    std::vector<std::string_view> count = SplitTokens(lines[1]);
    if (count.size() == 1 && IsInteger(count[0]) && (lines.size() == 2 || is_skel_record(lines[2])))
      return SkeletonFormat::kSkel;
  }
  if (data.empty()) return std::nullopt;

  std::vector<std::string_view> t0 = SplitTokens(data[0]);
  if (t0[0] == "v" || t0[0] == "l" || t0[0] == "e" || t0[0] == "o" || t0[0] == "g") {
    bool e_lines = content.find("\ne ") != std::string_view::npos ||
                   content.find("\ne\t") != std::string_view::npos;
    bool l_lines = content.find("\nl ") != std::string_view::npos ||
                   content.find("\nl\t") != std::string_view::npos || t0[0] == "l";
    if (e_lines && !l_lines) return SkeletonFormat::kCg;
    if (l_lines && !e_lines) return SkeletonFormat::kObj;
    if (!e_lines && !l_lines && t0[0] == "v") return SkeletonFormat::kObj;
    return std::nullopt;
  }
  // Headerless .skel: the count, then node records.
  if (t0.size() == 1 && IsInteger(t0[0]) && data.size() >= 2 && is_skel_record(data[1]))
    return SkeletonFormat::kSkel;
  // .cskel: "nv ne", then vertices.
  if (t0.size() == 2 && IsInteger(t0[0]) && IsInteger(t0[1]) &&
      (data.size() == 1 || (SplitTokens(data[1]).size() == 3 && AllNumbers(SplitTokens(data[1])))))
    return SkeletonFormat::kCskel;

  bool polylines = true, swc = true;
  bool same_first = data.size() >= 2;
  for (std::string_view l : data) {
    std::vector<std::string_view> t = SplitTokens(l);
    polylines = polylines && LooksLikePolylineLine(t);
    swc = swc && LooksLikeSwcLine(t);
    same_first = same_first && t[0] == t0[0];
  }
  if (polylines && swc) {
    // Lines like "2 0 0 0 1 0 0" fit both. SWC ids differ from line to line,
    // CGAL's per-edge records all start with 2; a lone SWC sample is a root.
    if (data.size() == 1) {
      std::int64_t parent;
      ParseInt64(t0[6], &parent);
      return parent < 0 ? SkeletonFormat::kSwc : SkeletonFormat::kPolylines;
    }
    return same_first ? SkeletonFormat::kPolylines : SkeletonFormat::kSwc;
  }
  if (polylines) return SkeletonFormat::kPolylines;
  if (swc) return SkeletonFormat::kSwc;
  return std::nullopt;
}

// Whether the first data lines of `content` fit the line pattern of a table
// format (SWC or polylines), which numeric content can fit both of.
bool FitsTablePattern(std::string_view content, SkeletonFormat format) {
  content = StripUtf8Bom(content);
  if (format != SkeletonFormat::kSwc && format != SkeletonFormat::kPolylines) return false;
  LineReader reader(content);
  std::string_view line;
  std::size_t checked = 0;
  while (checked < 8 && reader.line_number() < 400 && reader.NextNonBlank(&line)) {
    std::string_view t = Trim(line);
    if (t[0] == '#') continue;
    std::vector<std::string_view> tokens = SplitTokens(WithoutComment(t));
    if (format == SkeletonFormat::kSwc ? !LooksLikeSwcLine(tokens) : !LooksLikePolylineLine(tokens))
      return false;
    ++checked;
  }
  return checked > 0;
}

StatusOr<SkeletonFormat> DetectFormat(std::string_view content, std::string_view file_name) {
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, "skeleton"));
  std::optional<SkeletonFormat> by_name = FormatFromFileName(file_name);
  std::optional<SkeletonFormat> by_content = SniffFormat(content);
  if (by_name &&
      (!by_content || Compatible(*by_name, *by_content) || FitsTablePattern(content, *by_name)))
    return *by_name;
  if (by_content) return *by_content;
  return LineError(1, kUnknownFormat,
                   "cannot tell the skeleton format" +
                       (file_name.empty() ? std::string() : " of " + Quote(file_name)) +
                       " from its name or its content; give the format explicitly");
}

StatusOr<ImportResult> ReadSkeleton(std::string_view content, const ImportOptions& options,
                                    std::string_view file_name) {
  if (options.weld_tolerance &&
      (!std::isfinite(*options.weld_tolerance) || *options.weld_tolerance < 0))
    return Status::InvalidArgument("the weld tolerance must be finite and >= 0")
        .WithReason("BAD_OPTION");
  SkeletonFormat format;
  if (options.format) {
    format = *options.format;
  } else {
    SKL_ASSIGN_OR_RETURN(format, DetectFormat(content, file_name));
  }
  StatusOr<ImportResult> result = Status::Internal("unreachable");
  switch (format) {
    case SkeletonFormat::kSkel:
      result = ReadSkel(content);
      break;
    case SkeletonFormat::kCg:
      result = ReadCg(content);
      break;
    case SkeletonFormat::kCgr:
      result = ReadCgr(content);
      break;
    case SkeletonFormat::kCskel:
      result = ReadCskel(content);
      break;
    case SkeletonFormat::kPolylines:
      result = ReadPolylines(content, options.weld_tolerance);
      break;
    case SkeletonFormat::kSwc:
      result = ReadSwc(content);
      break;
    case SkeletonFormat::kObj:
      result = ReadObj(content, options.weld_tolerance);
      break;
    case SkeletonFormat::kNativeJson:
      result = ReadNativeJson(content);
      break;
  }
  if (!result.ok()) return result;
  std::optional<SkeletonFormat> by_name = FormatFromFileName(file_name);
  if (!options.format && by_name && !Compatible(*by_name, format)) {
    result->report.repairs.push_back(
        Repair{std::string(repair_kind::kFormatFromContent),
               1,
               "the file name says " + std::string(FormatName(*by_name)) + " but the content is " +
                   std::string(FormatName(format)) + "; read as " + std::string(FormatName(format)),
               {1},
               {}});
  }
  return result;
}

StatusOr<ImportResult> ReadSkeletonFile(const std::string& path, const ImportOptions& options) {
  SKL_ASSIGN_OR_RETURN(FileView file, FileView::Open(path));
  if (IsBlank(file.text())) return LineError(1, kEmptyFile, "the file " + path + " is empty");
  return ReadSkeleton(file.text(), options, path);
}

std::string WriteSkeleton(const Skeleton& skeleton, SkeletonFormat format, ExportReport* report,
                          const DocumentExtras* extras) {
  std::string out;
  switch (format) {
    case SkeletonFormat::kSkel:
      out = WriteSkel(skeleton, report);
      break;
    case SkeletonFormat::kCg:
      out = WriteCg(skeleton, report);
      break;
    case SkeletonFormat::kCgr:
      out = WriteCgr(skeleton, report);
      break;
    case SkeletonFormat::kCskel:
      out = WriteCskel(skeleton, report);
      break;
    case SkeletonFormat::kPolylines:
      out = WritePolylines(skeleton, report);
      break;
    case SkeletonFormat::kSwc:
      out = WriteSwc(skeleton, report);
      break;
    case SkeletonFormat::kObj:
      out = WriteObj(skeleton, report);
      break;
    case SkeletonFormat::kNativeJson:
      return WriteNativeJson(skeleton, extras, report);
  }
  if (report != nullptr && extras != nullptr) {
    if (!extras->comments.empty())
      report->lost.push_back({"comments", extras->comments.size(),
                              std::to_string(extras->comments.size()) +
                                  " review comments are kept by the native format only"});
    if (!extras->reviews.empty())
      report->lost.push_back({"review marks", extras->reviews.size(),
                              std::to_string(extras->reviews.size()) +
                                  " review marks are kept by the native format only"});
    if (!extras->name.empty())
      report->lost.push_back({"name", 0, "the document name is kept by the native format only"});
  }
  return out;
}

Status WriteSkeletonFile(const Skeleton& skeleton, const std::string& path,
                         std::optional<SkeletonFormat> format, ExportReport* report,
                         const DocumentExtras* extras) {
  if (!format) format = FormatFromFileName(path);
  if (!format)
    return Status::InvalidArgument("the extension of " + path +
                                   " names no skeleton format; give the format explicitly")
        .WithReason("UNKNOWN_FORMAT");
  return WriteTextFile(path, WriteSkeleton(skeleton, *format, report, extras));
}

}  // namespace skeletonlab
