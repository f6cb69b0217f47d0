// A file's header (Skeleton::header) as the readers build it: line by line,
// bytes that are not UTF-8 escaped, cut at kMaxHeaderBytes, both reported.
// Internal to the io library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "io/assembler.h"

namespace skeletonlab::io_internal {

class HeaderBuilder {
 public:
  explicit HeaderBuilder(RepairLog* log) : log_(log) {}

  // Adds one line of the header: its text without the comment marker, the
  // line break and a '\r' before it; `line` is its 1-based line in the file.
  // Invalid UTF-8 is kept with its bad bytes written as `\xNN`
  // (EscapeInvalidUtf8; HEADER_ESCAPED); once the header holds kMaxHeaderBytes,
  // the rest of the line and later lines are dropped (HEADER_CUT, counting the
  // lines not kept in full).
  void AddLine(std::string_view text, std::int64_t line);

  // The lines added so far, joined by '\n'.
  std::string Take() { return std::move(header_); }

 private:
  RepairLog* log_;
  std::string header_;
  std::size_t lines_ = 0;
  bool full_ = false;
};

// `*header` cut to kMaxHeaderBytes at a character boundary; HEADER_CUT at
// `line` when it was longer. `*header` must be valid UTF-8.
void CapHeader(std::string* header, std::int64_t line, RepairLog* log);

// The lines of `header` (split at '\n'): none for an empty header, else one
// more than it has line breaks. Calls f(std::string_view) for each.
template <typename F>
void ForEachHeaderLine(std::string_view header, F&& f) {
  if (header.empty()) return;
  while (true) {
    std::size_t nl = header.find('\n');
    if (nl == std::string_view::npos) {
      f(header);
      return;
    }
    f(header.substr(0, nl));
    header.remove_prefix(nl + 1);
  }
}

// Without a final '\r' (CRLF line ends).
inline std::string_view WithoutCarriageReturn(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

}  // namespace skeletonlab::io_internal
