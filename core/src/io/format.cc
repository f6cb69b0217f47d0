#include "skeletonlab/io/format.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace skeletonlab {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

std::string_view FormatName(SkeletonFormat format) {
  switch (format) {
    case SkeletonFormat::kSkel:
      return "skel";
    case SkeletonFormat::kCg:
      return "cg";
    case SkeletonFormat::kCgr:
      return "cgr";
    case SkeletonFormat::kCskel:
      return "cskel";
    case SkeletonFormat::kPolylines:
      return "polylines";
    case SkeletonFormat::kSwc:
      return "swc";
    case SkeletonFormat::kObj:
      return "obj";
    case SkeletonFormat::kNativeJson:
      return "json";
  }
  return "unknown";
}

std::string_view FormatExtension(SkeletonFormat format) {
  switch (format) {
    case SkeletonFormat::kSkel:
      return ".skel";
    case SkeletonFormat::kCg:
      return ".cg";
    case SkeletonFormat::kCgr:
      return ".cgr";
    case SkeletonFormat::kCskel:
      return ".cskel";
    case SkeletonFormat::kPolylines:
      return ".polylines.txt";
    case SkeletonFormat::kSwc:
      return ".swc";
    case SkeletonFormat::kObj:
      return ".obj";
    case SkeletonFormat::kNativeJson:
      return ".json";
  }
  return "";
}

std::optional<SkeletonFormat> FormatFromName(std::string_view name) {
  std::string n = Lower(name);
  if (!n.empty() && n[0] == '.') n.erase(0, 1);
  for (SkeletonFormat f : kAllSkeletonFormats) {
    std::string_view ext = FormatExtension(f);
    if (n == FormatName(f) || n == ext.substr(1)) return f;
  }
  if (n == "cgal" || n == "polylines") return SkeletonFormat::kPolylines;
  if (n == "native" || n == "skeletonlab") return SkeletonFormat::kNativeJson;
  return std::nullopt;
}

std::optional<SkeletonFormat> FormatFromFileName(std::string_view file_name) {
  std::size_t slash = file_name.find_last_of("/\\");
  if (slash != std::string_view::npos) file_name = file_name.substr(slash + 1);
  std::string n = Lower(file_name);
  if (EndsWith(n, ".polylines.txt") || EndsWith(n, ".polylines") || EndsWith(n, ".cgal"))
    return SkeletonFormat::kPolylines;
  std::size_t dot = n.rfind('.');
  if (dot == std::string::npos || dot == 0) return std::nullopt;
  std::string ext = n.substr(dot);
  if (ext == ".txt") return std::nullopt;
  for (SkeletonFormat f : kAllSkeletonFormats)
    if (ext == FormatExtension(f)) return f;
  return std::nullopt;
}

bool FormatIsLossless(SkeletonFormat format) {
  return format == SkeletonFormat::kSkel || format == SkeletonFormat::kNativeJson;
}

}  // namespace skeletonlab
