#include "skeletonlab/io/report.h"

#include <string>

namespace skeletonlab {
namespace {

std::string Plural(std::size_t n, std::string_view word) {
  std::string s = std::to_string(n) + " " + std::string(word);
  if (n != 1) s += "s";
  return s;
}

}  // namespace

const Repair* ImportReport::Find(std::string_view kind) const {
  for (const Repair& r : repairs)
    if (r.kind == kind) return &r;
  return nullptr;
}

std::size_t ImportReport::Count(std::string_view kind) const {
  const Repair* r = Find(kind);
  return r == nullptr ? 0 : r->count;
}

std::string ImportReport::Summary() const {
  std::string s = std::string(FormatName(format)) + ": " + Plural(nodes, "node") + ", " +
                  Plural(links, "link") + ", " + Plural(components, "component");
  for (const Repair& r : repairs) {
    s += "; ";
    s += r.kind;
    s += " x";
    s += std::to_string(r.count);
    s += " (";
    s += r.message;
    if (!r.lines.empty()) {
      s += r.lines.size() == 1 ? "; line" : "; lines";
      for (std::size_t i = 0; i < r.lines.size(); ++i) {
        s += i == 0 ? " " : ", ";
        s += std::to_string(r.lines[i]);
      }
    }
    s += ")";
  }
  return s;
}

bool ExportReport::Lost(std::string_view what) const {
  for (const Loss& l : lost)
    if (l.what == what) return true;
  return false;
}

std::string ExportReport::Summary() const {
  std::string s = std::string(FormatName(format)) + ": wrote " + Plural(nodes, "node") + ", " +
                  Plural(links, "link");
  if (lost.empty()) return s + "; nothing lost";
  s += "; lost:";
  for (std::size_t i = 0; i < lost.size(); ++i) {
    s += i == 0 ? " " : "; ";
    s += lost[i].message;
  }
  return s;
}

}  // namespace skeletonlab
