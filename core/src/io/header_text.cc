#include "io/header_text.h"

#include "skeletonlab/io/report.h"
#include "skeletonlab/text/utf8.h"

namespace skeletonlab::io_internal {
namespace {

static_assert(kMaxHeaderBytes == 64 * 1024, "kCutMessage names the limit");
constexpr std::string_view kCutMessage =
    "header lines past the 64 KiB a header keeps, not kept in full (the header is cut there)";

// The longest prefix of valid UTF-8 `text` of at most `room` bytes that ends
// at a character boundary.
std::string_view FittingPrefix(std::string_view text, std::size_t room) {
  if (text.size() <= room) return text;
  std::size_t end = room;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return text.substr(0, end);
}

}  // namespace

void HeaderBuilder::AddLine(std::string_view text, std::int64_t line) {
  if (full_) {
    log_->Add(repair_kind::kHeaderCut, kCutMessage, line);
    return;
  }
  std::string escaped;
  if (!IsValidUtf8(text)) {
    escaped = EscapeInvalidUtf8(text);
    text = escaped;
    log_->Add(repair_kind::kHeaderEscaped,
              "header lines that are not valid UTF-8, kept with their bad bytes written as \\xNN",
              line);
  }
  const std::size_t separator = lines_ > 0 ? 1 : 0;
  if (header_.size() + separator + text.size() > kMaxHeaderBytes) {
    full_ = true;
    log_->Add(repair_kind::kHeaderCut, kCutMessage, line);
    if (header_.size() + separator >= kMaxHeaderBytes) return;
    text = FittingPrefix(text, kMaxHeaderBytes - header_.size() - separator);
  }
  if (separator) header_ += '\n';
  header_ += text;
  ++lines_;
}

void CapHeader(std::string* header, std::int64_t line, RepairLog* log) {
  if (header->size() <= kMaxHeaderBytes) return;
  std::string_view kept = FittingPrefix(*header, kMaxHeaderBytes);
  std::string_view rest = std::string_view(*header).substr(kept.size());
  std::size_t lines = 1;  // lines not kept in full
  for (char c : rest) lines += c == '\n';
  if (!rest.empty() && rest.front() == '\n') --lines;  // cut at a line break
  log->Add(repair_kind::kHeaderCut, kCutMessage, line, std::nullopt, lines);
  header->resize(kept.size());
}

}  // namespace skeletonlab::io_internal
